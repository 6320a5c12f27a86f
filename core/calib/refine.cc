#include "core/calib/refine.h"

#include <atomic>
#include <cmath>
#include <limits>

#include "core/base/parallel.h"
#include "core/base/timer.h"
#include "core/localize/nelder_mead.h"

namespace camloc::calib {
namespace {

std::vector<double> Offsets(double half, int steps) {
  std::vector<double> v(steps);
  for (int i = 0; i < steps; ++i) v[i] = -half + 2 * half * i / (steps - 1);
  return v;
}

// Scores poses in parallel; false when cancelled.
bool ScoreAll(const AlignmentScorer& scorer, const std::vector<Pose>& poses, std::vector<double>* out,
              Progress* progress, int threads, const std::string& what) {
  out->assign(poses.size(), 0.0);
  std::atomic<int64_t> done{0};
  std::atomic<bool> cancelled{false};
  ParallelFor(static_cast<int64_t>(poses.size()), threads, [&](int64_t b, int64_t e, int) {
    for (int64_t i = b; i < e; ++i) {
      if (cancelled.load() || (progress && progress->Cancelled())) {
        cancelled = true;
        return;
      }
      (*out)[i] = scorer.Score(poses[i]);
      const int64_t d = ++done;
      if (progress) progress->Report(d, static_cast<int64_t>(poses.size()), what);
    }
  });
  return !cancelled.load();
}

}  // namespace

Status RefineOptions::Check() const {
  if (max_evaluations < 1) return Status::Error("refine: max_evaluations must be >= 1");
  if (restarts < 0) return Status::Error("refine: restarts must be >= 0");
  if (!(step_trans_m > 0) || !(step_rot_deg > 0)) return Status::Error("refine: steps must be positive");
  if (!(coarse_scale >= 0 && coarse_scale < 1)) return Status::Error("refine: coarse_scale must be in [0, 1)");
  if (!(coarse_blur_px >= 0)) return Status::Error("refine: coarse_blur_px must be >= 0");
  if (!(max_change_trans_m > 0) || !(max_change_rot_deg > 0))
    return Status::Error("refine: the trust region (max_change_*) must be positive");
  return Status::Ok();
}

Result<Sweep1D> SweepAxis(const AlignmentScorer& scorer, const Pose& center, Axis axis, double half_range, int steps,
                          Progress* progress, int threads) {
  if (steps < 2 || !(half_range > 0))
    return Result<Sweep1D>::Error("sweep: need steps >= 2 and a positive half range");
  Sweep1D s;
  s.axis = axis;
  s.offsets = Offsets(half_range, steps);
  std::vector<Pose> poses;
  for (double o : s.offsets) {
    Correction c;
    c[axis] = o;
    poses.push_back(ApplyCorrection(center, c));
  }
  if (!ScoreAll(scorer, poses, &s.scores, progress, threads, std::string("sweep ") + ToString(axis)))
    return Result<Sweep1D>::Error("sweep: cancelled");
  s.best = static_cast<size_t>(std::max_element(s.scores.begin(), s.scores.end()) - s.scores.begin());
  return s;
}

Result<Sweep2D> SweepAxes(const AlignmentScorer& scorer, const Pose& center, Axis a, double half_a, Axis b,
                          double half_b, int steps, Progress* progress, int threads) {
  if (steps < 2 || !(half_a > 0) || !(half_b > 0) || a == b)
    return Result<Sweep2D>::Error("sweep: need steps >= 2, positive half ranges and two different axes");
  Sweep2D s;
  s.axis_a = a;
  s.axis_b = b;
  s.offsets_a = Offsets(half_a, steps);
  s.offsets_b = Offsets(half_b, steps);
  std::vector<Pose> poses;
  for (double ob : s.offsets_b)
    for (double oa : s.offsets_a) {
      Correction c;
      c[a] = oa;
      c[b] = ob;
      poses.push_back(ApplyCorrection(center, c));
    }
  std::vector<double> v;
  if (!ScoreAll(scorer, poses, &v, progress, threads, "sweep " + std::string(ToString(a)) + "/" + ToString(b)))
    return Result<Sweep2D>::Error("sweep: cancelled");
  s.scores = cv::Mat(steps, steps, CV_64FC1);
  for (int r = 0; r < steps; ++r)
    for (int c = 0; c < steps; ++c) s.scores.at<double>(r, c) = v[static_cast<size_t>(r) * steps + c];
  return s;
}

namespace {

// One Nelder-Mead run from `initial`.
RefineResult RefineOnce(const AlignmentScorer& scorer, const Pose& initial, const Pose& anchor,
                        const RefineOptions& options, Progress* progress) {
  Timer timer;
  RefineResult res;
  res.initial = initial;
  res.score_before = scorer.Score(initial);
  // Unknowns: the correction in units of 1 cm and 0.1 deg, so one tolerance fits both.
  const int n = options.refine_translation ? 6 : 3;
  const double kTransUnit = 0.01, kRotUnit = 0.1;
  auto to_correction = [&](const Eigen::VectorXd& x) {
    Correction c;
    if (options.refine_translation) {
      c.values.head<3>() = x.head<3>() * kTransUnit;
      c.values.tail<3>() = x.tail<3>() * kRotUnit;
    } else {
      c.values.tail<3>() = x * kRotUnit;
    }
    return c;
  };
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(n), step(n);
  for (int i = 0; i < n; ++i) {
    const bool rot = !options.refine_translation || i >= 3;
    step(i) = rot ? options.step_rot_deg / kRotUnit : options.step_trans_m / kTransUnit;
  }
  localize::NelderMeadOptions nm;
  nm.max_evaluations = options.max_evaluations;
  nm.f_tolerance = 1e-7;  // NMI differences of interest are ~1e-4
  nm.x_tolerance = 0.05;  // 0.5 mm, 0.005 deg
  // Nelder-Mead gets the progress for its cancel only; evaluations are reported below.
  struct CancelOnly : Progress {
    Progress* outer;
    explicit CancelOnly(Progress* o) : outer(o) {}
    void Report(int64_t, int64_t, const std::string&) override {}
    bool Cancelled() const override { return outer && outer->Cancelled(); }
  } cancel_only(progress);
  int evals = 0;
  auto f = [&](const Eigen::VectorXd& x) {
    ++evals;
    if (progress) progress->Report(evals, options.max_evaluations, "refining extrinsic");
    const Pose candidate = ApplyCorrection(initial, to_correction(x));
    const ExtrinsicError from_anchor = CompareExtrinsics(candidate, anchor);
    if (from_anchor.trans_m > options.max_change_trans_m || from_anchor.rot_deg > options.max_change_rot_deg)
      return std::numeric_limits<double>::infinity();
    return -scorer.Score(candidate);
  };
  const localize::NelderMeadResult r =
      localize::MinimizeNelderMead(f, x0, step, nm, {}, progress ? &cancel_only : nullptr);
  res.evaluations = r.evaluations;
  res.converged = r.converged;
  res.cancelled = r.stopped;
  Correction best = to_correction(r.x);
  double best_score = -r.f;
  if (!(best_score > res.score_before)) {  // never return something worse than the start
    best = Correction();
    best_score = res.score_before;
  }
  res.refined = ApplyCorrection(initial, best);
  res.score_after = best_score;
  res.change = CorrectionBetween(initial, res.refined);
  res.change_size = CompareExtrinsics(res.refined, initial);
  res.seconds = timer.Seconds();
  return res;
}

}  // namespace

RefineResult RefineExtrinsic(const AlignmentScorer& scorer, const Pose& initial, const RefineOptions& options,
                             Progress* progress) {
  const Status st = options.Check();
  CAMLOC_CHECK(st.ok(), st.message());
  Timer timer;
  RefineResult total;
  total.initial = initial;
  total.refined = initial;
  total.score_before = total.score_after = scorer.Score(initial);
  auto run = [&](RefineOptions o) {
    RefineResult r = RefineOnce(scorer, total.refined, initial, o, progress);
    total.evaluations += r.evaluations;
    total.converged = r.converged;
    total.cancelled = total.cancelled || r.cancelled;
    if (r.score_after > total.score_after) {
      total.refined = r.refined;
      total.score_after = r.score_after;
    }
  };
  if (options.rotation_first && options.refine_translation) {
    RefineOptions o = options;
    o.refine_translation = false;
    run(o);
  }
  RefineOptions o = options;
  for (int k = 0; k <= options.restarts && !total.cancelled; ++k) {
    run(o);
    o.step_trans_m *= 0.5;
    o.step_rot_deg *= 0.5;
  }
  total.change = CorrectionBetween(initial, total.refined);
  total.change_size = CompareExtrinsics(total.refined, initial);
  total.seconds = timer.Seconds();
  return total;
}

Result<RefineResult> RefineExtrinsic(const cv::Mat& image, const PointCloud& scan, const PinholeCamera& camera,
                                     const ScoreOptions& score, const Pose& initial, const RefineOptions& options,
                                     Progress* progress) {
  CAMLOC_RETURN_IF_ERROR(options.Check());
  Timer timer;
  Pose start = initial;
  int evaluations = 0;
  bool cancelled = false;
  if (options.coarse_scale > 0) {
    ScoreOptions coarse = score;
    coarse.image_scale = score.image_scale * options.coarse_scale;
    coarse.image_blur_sigma_px = std::max(score.image_blur_sigma_px, options.coarse_blur_px);
    coarse.edge_window_px = std::max(2, static_cast<int>(std::lround(score.edge_window_px * options.coarse_scale)));
    auto scorer = AlignmentScorer::Create(image, scan, camera, coarse, &initial);
    CAMLOC_RETURN_IF_ERROR(scorer);
    const RefineResult r = RefineExtrinsic(**scorer, start, options, progress);
    start = r.refined;
    evaluations += r.evaluations;
    cancelled = r.cancelled;
  }
  auto scorer = AlignmentScorer::Create(image, scan, camera, score, &initial);
  CAMLOC_RETURN_IF_ERROR(scorer);
  RefineResult fine;
  if (cancelled) {
    fine.refined = start;
    fine.score_after = (*scorer)->Score(start);
    fine.cancelled = true;
  } else {
    RefineOptions o = options;
    o.step_trans_m *= 0.5;
    o.step_rot_deg *= 0.5;
    fine = RefineExtrinsic(**scorer, start, o, progress);
  }
  fine.initial = initial;
  fine.score_before = (*scorer)->Score(initial);
  if (fine.score_after < fine.score_before) {  // the coarse stage misled: keep the start
    fine.refined = initial;
    fine.score_after = fine.score_before;
  }
  fine.change = CorrectionBetween(initial, fine.refined);
  fine.change_size = CompareExtrinsics(fine.refined, initial);
  fine.evaluations += evaluations;
  fine.seconds = timer.Seconds();
  return fine;
}

Correction RandomCorrection(double trans_m, double rot_deg, std::mt19937_64& rng) {
  std::normal_distribution<double> n(0, 1);
  auto unit = [&] {
    Eigen::Vector3d v;
    do v = Eigen::Vector3d(n(rng), n(rng), n(rng));
    while (v.norm() < 1e-9);
    return v.normalized();
  };
  const Eigen::Vector3d t = unit() * trans_m;
  const Eigen::Vector3d axis = unit();
  const Eigen::Vector3d rpy = RollPitchYawFromRotationVector(axis * DegToRad(rot_deg));
  Correction c;
  c.values.head<3>() = t;
  c.values.tail<3>() = rpy * RadToDeg(1.0);
  return c;
}

}  // namespace camloc::calib
