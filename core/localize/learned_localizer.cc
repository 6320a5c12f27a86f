#include "core/localize/learned_localizer.h"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <opencv2/imgproc.hpp>
#include <string>
#include <utility>

#include "core/base/enum_names.h"
#include "core/base/mix64.h"
#include "core/base/parallel.h"
#include "core/base/timer.h"
#include "core/geometry/perturb.h"

namespace camloc::localize {

namespace {
Status Field(bool ok, const std::string& what) {
  return ok ? Status::Ok() : Status::Error("learned localizer options: " + what);
}

// The frame's image as the network wants it: BGR at the input size.
cv::Mat NetworkImage(const cv::Mat& image, int width, int height) {
  cv::Mat bgr;
  if (image.channels() == 1)
    cv::cvtColor(image, bgr, cv::COLOR_GRAY2BGR);
  else
    bgr = image;
  if (bgr.cols == width && bgr.rows == height) return bgr;
  cv::Mat out;
  cv::resize(bgr, out, cv::Size(width, height), 0, 0,
             width < bgr.cols ? cv::INTER_AREA : cv::INTER_LINEAR);
  return out;
}
}  // namespace

uint64_t FrameSeed(uint64_t seed, int64_t frame_index) {
  return Mix64(seed ^ Mix64(static_cast<uint64_t>(frame_index)));
}

render::RenderOptions LearnedLocalizerOptions::DefaultRenderOptions() {
  render::RenderOptions r;
  r.occlusion_filter = true;
  r.occlusion_window_px = 5;
  return r;
}

Status LearnedLocalizerOptions::Check() const {
  CAMLOC_RETURN_IF_ERROR(Field(num_candidates >= 1 && num_candidates <= 256,
                               "num_candidates must be in 1..256, got " + std::to_string(num_candidates)));
  CAMLOC_RETURN_IF_ERROR(Field(max_iterations >= 1 && max_iterations <= 1000,
                               "max_iterations must be in 1..1000, got " + std::to_string(max_iterations)));
  CAMLOC_RETURN_IF_ERROR(Field(std::isfinite(stop_trans_m) && stop_trans_m >= 0, "stop_trans_m must be finite and >= 0"));
  CAMLOC_RETURN_IF_ERROR(Field(std::isfinite(stop_rot_deg) && stop_rot_deg >= 0, "stop_rot_deg must be finite and >= 0"));
  CAMLOC_RETURN_IF_ERROR(Field(std::isfinite(spread_trans_m) && spread_trans_m >= 0, "spread_trans_m must be finite and >= 0"));
  CAMLOC_RETURN_IF_ERROR(Field(std::isfinite(spread_rot_deg) && spread_rot_deg >= 0 && spread_rot_deg <= 90,
                               "spread_rot_deg must be in [0, 90]"));
  CAMLOC_RETURN_IF_ERROR(Field(spread_shrink > 0 && spread_shrink <= 1, "spread_shrink must be in (0, 1]"));
  CAMLOC_RETURN_IF_ERROR(Field(std::isfinite(value_temperature) && value_temperature > 0,
                               "value_temperature must be finite and > 0"));
  CAMLOC_RETURN_IF_ERROR(Field(threads >= 0, "threads must be >= 0"));
  CAMLOC_RETURN_IF_ERROR(Field(!(forward_only && correct_rotation),
                               "forward_only applies the forward translation alone: it needs correct_rotation false"));
  CAMLOC_RETURN_IF_ERROR(Field(!forward_vertical || forward_only, "forward_vertical needs forward_only"));
  const Status r = render.Check();
  if (!r.ok()) return Status::Error("learned localizer options: render: " + r.message());
  return Status::Ok();
}

int LearnedLocalizerOptions::EffectiveCandidates(bool predictor_has_value) const {
  if (fusion == CandidateFusion::kMean) return num_candidates;
  return use_value && predictor_has_value ? num_candidates : 1;
}

LearnedLocalizerOptions LearnedLocalizerOptions::RefineStage(int iterations, int candidates, int stage,
                                                             bool last) const {
  LearnedLocalizerOptions r = *this;
  r.num_candidates = candidates;
  r.max_iterations = iterations;
  r.use_value = true;
  r.score_final = last;
  r.seed = seed + 7919 + static_cast<uint64_t>(stage);
  return r;
}

LearnedLocalizerOptions LearnedLocalizerOptions::TranslationStage(int stage, bool last) const {
  LearnedLocalizerOptions r = RefineStage(1, 1, stage, last);
  r.correct_rotation = false;
  return r;
}

LearnedLocalizerOptions LearnedLocalizerOptions::ForwardStage(int stage, bool last, bool vertical) const {
  LearnedLocalizerOptions r = TranslationStage(stage, last);
  r.forward_only = true;
  r.forward_vertical = vertical;
  return r;
}

constexpr EnumName<CandidateFusion> kFusionNames[] = {
    {CandidateFusion::kBest, "best"}, {CandidateFusion::kMean, "mean"}, {CandidateFusion::kValueWeighted, "weighted"}};

std::string ToString(CandidateFusion f) { return NameOf(kFusionNames, f); }

Result<CandidateFusion> ParseCandidateFusion(const std::string& name) {
  return ParseName(kFusionNames, name, "candidate fusion");
}


LearnedLocalizer::LearnedLocalizer(std::shared_ptr<const render::DepthRenderer> renderer,
                                   std::shared_ptr<const PosePredictor> predictor,
                                   const LearnedLocalizerOptions& options)
    : renderer_(std::move(renderer)), predictor_(std::move(predictor)), options_(options) {
  CAMLOC_CHECK(renderer_ != nullptr, "LearnedLocalizer needs a renderer");
  CAMLOC_CHECK(predictor_ != nullptr, "LearnedLocalizer needs a predictor");
  const Status st = options_.Check();
  CAMLOC_CHECK(st.ok(), st.message());
  CAMLOC_CHECK(predictor_->input_width() > 0 && predictor_->input_height() > 0, "predictor input size must be positive");
}

Result<LocalizationResult> LearnedLocalizer::Localize(const Frame& frame, const Pose& initial,
                                                      Progress* progress) const {
  const Timer total;
  CAMLOC_RETURN_IF_ERROR(CheckFrame(frame));
  if (!initial.IsFinite())
    return Result<LocalizationResult>::Error("frame " + std::to_string(frame.index) +
                                             ": the initial pose is not finite (NaN or infinite values)");
  if (!renderer_->index_status().ok())
    return Result<LocalizationResult>::Error("the map cannot be rendered: " + renderer_->index_status().message());
  if (renderer_->index().empty())
    return Result<LocalizationResult>::Error("the map is empty: it has no points to render");

  const int w = predictor_->input_width(), h = predictor_->input_height();
  const PinholeCamera camera = frame.camera.Rescaled(w, h);
  const cv::Mat rgb = NetworkImage(frame.image, w, h);
  const bool value_used = options_.use_value && predictor_->has_value();
  const int k = options_.EffectiveCandidates(predictor_->has_value());
  const int threads = options_.threads > 0 ? options_.threads : HardwareThreads();
  render::RenderOptions ropt = options_.render;
  const bool with_intensity = predictor_->wants_intensity();
  ropt.intensity = with_intensity;
  ropt.splat_radius_px = predictor_->depth_splat_px();
  if (with_intensity && !renderer_->index().points().has_intensity())
    return Result<LocalizationResult>::Error("the model (" + predictor_->name() +
                                             ") takes map intensity, but the map has none");
  // Candidates are rendered in parallel, each on one thread.
  if (k > 1 && threads > 1) ropt.threads = 1;

  PoseSampler sampler(FrameSeed(options_.seed, frame.index));
  LocalizationResult res;
  res.method = name();
  res.initial = initial;
  res.world_from_camera = initial;
  Pose estimate = initial;
  double spread_t = options_.spread_trans_m, spread_r = options_.spread_rot_deg;

  std::vector<Pose> poses;
  std::vector<cv::Mat> depths, intensities;
  // Renders `poses` into `depths`; false (with *error) when a render fails.
  auto render_all = [&](std::string* error) {
    depths.assign(poses.size(), cv::Mat());
    intensities.assign(with_intensity ? poses.size() : 0, cv::Mat());
    std::mutex mu;
    auto render_one = [&](int64_t i) {
      auto r = renderer_->Render(camera, poses[i].Inverse(), ropt);
      if (!r.ok()) {
        std::lock_guard<std::mutex> lock(mu);
        if (error->empty()) *error = r.message();
        return;
      }
      if (with_intensity) {
        if (r->intensity.empty()) {
          std::lock_guard<std::mutex> lock(mu);
          if (error->empty()) *error = "the renderer produced no intensity image";
          return;
        }
        intensities[i] = std::move(r->intensity);
      }
      depths[i] = std::move(r->depth);
    };
    const int64_t n = static_cast<int64_t>(poses.size());
    const int workers = n > 1 ? static_cast<int>(std::min<int64_t>(threads, n)) : 1;
#if defined(CAMLOC_LOCALIZE_OPENMP)
    // On the OpenMP threads LibTorch runs on: after a network call they spin-wait for the
    // next one, and threads of our own would compete with them for the cores (rendering
    // took 1.6-2.1x as long; README, "Localization", "Benchmark").
#pragma omp parallel for num_threads(workers) schedule(dynamic, 1)
    for (int64_t i = 0; i < n; ++i) render_one(i);
#else
    ParallelFor(n, workers, [&](int64_t b, int64_t e, int) {
      for (int64_t i = b; i < e; ++i) render_one(i);
    });
#endif
    return error->empty();
  };

  res.stop_reason = StopReason::kMaxIterations;
  for (int it = 0; it < options_.max_iterations; ++it) {
    if (progress && progress->Cancelled()) {
      res.stop_reason = StopReason::kCancelled;
      break;
    }
    const Timer iter_timer;
    IterationTrace tr;
    tr.pose_before = estimate;
    tr.spread_trans_m = k > 1 ? spread_t : 0.0;
    tr.spread_rot_deg = k > 1 ? spread_r : 0.0;
    poses.assign(1, estimate);
    const PerturbationRange range = PerturbationRange::Symmetric(spread_t, spread_r);
    for (int j = 1; j < k; ++j) poses.push_back(sampler.Perturb(estimate, range));

    Timer t;
    std::string error;
    if (!render_all(&error))
      return Result<LocalizationResult>::Error("frame " + std::to_string(frame.index) + ", iteration " +
                                               std::to_string(it) + ": rendering failed: " + error);
    tr.render_ms = t.Millis();
    t.Restart();
    const std::vector<Prediction> pred = predictor_->Predict(rgb, depths, intensities, poses, camera);
    tr.predict_ms = t.Millis();
    if (pred.size() != poses.size())
      return Result<LocalizationResult>::Error("the predictor returned " + std::to_string(pred.size()) +
                                               " predictions for " + std::to_string(poses.size()) + " depth images");
    res.evaluations += static_cast<int>(poses.size());

    int best = 0;
    tr.candidates.resize(poses.size());
    for (size_t j = 0; j < poses.size(); ++j) {
      CandidateTrace& c = tr.candidates[j];
      c.world_from_camera = poses[j];
      c.delta = pred[j].delta();
      if (options_.correct_rotation) {
        c.corrected = poses[j] * c.delta;
      } else {
        const Eigen::Vector3d& d = c.delta.translation();
        const Eigen::Vector3d t =
            options_.forward_only ? Eigen::Vector3d(0, options_.forward_vertical ? d.y() : 0.0, d.z()) : d;
        c.corrected = poses[j] * Pose(Eigen::Quaterniond::Identity(), t);
      }
      c.value = pred[j].has_value ? pred[j].value : kNoValue;
      if (value_used && std::isfinite(c.value) && !(tr.candidates[best].value >= c.value)) best = static_cast<int>(j);
    }
    tr.chosen = best;
    tr.value = tr.candidates[best].value;
    tr.pose_after = tr.candidates[best].corrected;
    const bool weighted = options_.fusion == CandidateFusion::kValueWeighted && value_used;
    if (poses.size() > 1 && (options_.fusion == CandidateFusion::kMean || weighted)) {
      std::vector<Pose> corrected;
      std::vector<double> w;
      const double vmax = tr.candidates[best].value;
      for (const CandidateTrace& c : tr.candidates) {
        corrected.push_back(c.corrected);
        const bool v_ok = std::isfinite(c.value) && std::isfinite(vmax);
        w.push_back(weighted && v_ok ? std::exp((c.value - vmax) / options_.value_temperature) : 1.0);
      }
      tr.pose_after = MeanPose(corrected, w);
    }
    if (!tr.pose_after.IsFinite())
      return Result<LocalizationResult>::Error("frame " + std::to_string(frame.index) + ", iteration " +
                                               std::to_string(it) + ": the network predicted a non-finite pose update");
    PoseStep(tr.pose_before, tr.pose_after, &tr.step_trans_m, &tr.step_rot_deg);
    tr.total_ms = iter_timer.Millis();
    estimate = tr.pose_after;
    res.world_from_camera = estimate;
    res.value = tr.value;
    const bool converged = tr.step_trans_m < options_.stop_trans_m && tr.step_rot_deg < options_.stop_rot_deg;
    res.iterations.push_back(std::move(tr));
    if (progress) progress->Report(it + 1, options_.max_iterations, "localize");
    if (converged) {
      res.stop_reason = StopReason::kConverged;
      break;
    }
    spread_t *= options_.spread_shrink;
    spread_r *= options_.spread_shrink;
  }

  if (predictor_->has_value() && options_.score_final && !res.iterations.empty()) {
    poses.assign(1, estimate);
    std::string error;
    if (!render_all(&error))
      return Result<LocalizationResult>::Error("frame " + std::to_string(frame.index) + ": rendering the estimate failed: " + error);
    const auto pred = predictor_->Predict(rgb, depths, intensities, poses, camera);
    ++res.evaluations;
    res.value = !pred.empty() && pred[0].has_value ? pred[0].value : kNoValue;
  } else if (!predictor_->has_value()) {
    res.value = kNoValue;
  }
  res.total_ms = total.Millis();
  return res;
}

}  // namespace camloc::localize
