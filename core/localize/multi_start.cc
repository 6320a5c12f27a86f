#include "core/localize/multi_start.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "core/geometry/perturb.h"
#include "core/localize/learned_localizer.h"

namespace camloc::localize {

std::string ToString(StartFusion fusion) { return fusion == StartFusion::kMean ? "mean" : "chosen"; }

Result<StartFusion> ParseStartFusion(const std::string& name) {
  if (name == "chosen") return StartFusion::kChosen;
  if (name == "mean") return StartFusion::kMean;
  return Result<StartFusion>::Error("unknown start fusion '" + name + "' (expected chosen or mean)");
}

namespace {

// The mean of poses close together: translations averaged, rotations by the normalised
// mean of their quaternions, each sign-aligned with the first's.
Pose MeanPose(const std::vector<Pose>& poses) {
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  Eigen::Vector4d q = Eigen::Vector4d::Zero();
  const Eigen::Vector4d q0 = poses.front().rotation().coeffs();
  for (const Pose& p : poses) {
    t += p.translation();
    Eigen::Vector4d c = p.rotation().coeffs();
    if (c.dot(q0) < 0) c = -c;
    q += c;
  }
  Eigen::Quaterniond mean(q(3), q(0), q(1), q(2));
  mean.normalize();
  return Pose(mean, t / static_cast<double>(poses.size()));
}

}  // namespace

Status MultiStartOptions::Check() const {
  auto err = [](const std::string& m) { return Status::Error("multi-start options: " + m); };
  if (starts < 1 || starts > 64) return err("starts must be in 1..64, got " + std::to_string(starts));
  if (!std::isfinite(spread_trans_m) || spread_trans_m < 0) return err("the translation spread must be finite and >= 0");
  if (!std::isfinite(spread_rot_deg) || spread_rot_deg < 0 || spread_rot_deg > 90)
    return err("the rotation spread must be in [0, 90] degrees");
  if (!std::isfinite(radius_m) || radius_m <= 0) return err("the agreement radius must be finite and > 0");
  return Status::Ok();
}

MultiStartLocalizer::MultiStartLocalizer(std::shared_ptr<const Localizer> inner, const MultiStartOptions& options)
    : inner_(std::move(inner)), options_(options) {
  CAMLOC_CHECK(inner_ != nullptr, "MultiStartLocalizer needs a localizer");
  const Status st = options_.Check();
  CAMLOC_CHECK(st.ok(), st.message());
}

std::string MultiStartLocalizer::name() const { return inner_->name(); }

Result<LocalizationResult> MultiStartLocalizer::Localize(const Frame& frame, const Pose& initial,
                                                         Progress* progress) const {
  if (!initial.IsFinite())
    return Result<LocalizationResult>::Error("frame " + std::to_string(frame.index) +
                                             ": the initial pose is not finite (NaN or infinite values)");
  // Its own stream: the starts do not follow the inner localizer's candidates.
  PoseSampler sampler(FrameSeed(options_.seed ^ 0x5ea7u, frame.index));
  const PerturbationRange range = PerturbationRange::Symmetric(options_.spread_trans_m, options_.spread_rot_deg);
  std::vector<LocalizationResult> runs;
  bool cancelled = false;
  for (int s = 0; s < options_.starts; ++s) {
    const Pose start = s == 0 ? initial : sampler.Perturb(initial, range);
    auto r = inner_->Localize(frame, start, progress);
    if (!r.ok()) {
      return options_.starts == 1 ? r
                                  : Result<LocalizationResult>::Error("start " + std::to_string(s + 1) + " of " +
                                                                      std::to_string(options_.starts) + ": " + r.message());
    }
    cancelled = r->stop_reason == StopReason::kCancelled;
    runs.push_back(std::move(*r));
    if (cancelled) break;
  }
  const size_t n = runs.size();
  auto distance = [&](size_t i, size_t j) {
    return (runs[i].world_from_camera.translation() - runs[j].world_from_camera.translation()).norm();
  };
  size_t best = 0;
  double best_cost = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < n; ++i) {
    double cost = 0;
    for (size_t j = 0; j < n; ++j)
      if (j != i) cost += std::min(distance(i, j), options_.radius_m);
    if (cost < best_cost) best_cost = cost, best = i;
  }
  std::vector<double> others;
  int agreeing = 1, evaluations = 0;
  double total_ms = 0;
  for (size_t j = 0; j < n; ++j) {
    evaluations += runs[j].evaluations;
    total_ms += runs[j].total_ms;
    if (j == best) continue;
    others.push_back(distance(best, j));
    if (others.back() < options_.radius_m) ++agreeing;
  }
  // The ends to average (kMean): the chosen one first, then those that agree with it.
  std::vector<Pose> agreeing_ends{runs[best].world_from_camera};
  std::vector<CandidateTrace> agreeing_traces(1);
  for (size_t j = 0; j < n; ++j) {
    if (j == best || distance(best, j) >= options_.radius_m) continue;
    agreeing_ends.push_back(runs[j].world_from_camera);
    agreeing_traces.emplace_back();
    agreeing_traces.back().world_from_camera = agreeing_traces.back().corrected = runs[j].world_from_camera;
    agreeing_traces.back().value = runs[j].value;
  }
  agreeing_traces.front().world_from_camera = agreeing_traces.front().corrected = runs[best].world_from_camera;
  agreeing_traces.front().value = runs[best].value;
  LocalizationResult out = std::move(runs[best]);
  if (options_.fusion == StartFusion::kMean) {
    IterationTrace it;
    it.pose_before = out.world_from_camera;
    it.candidates = std::move(agreeing_traces);
    it.chosen = 0;
    it.pose_after = MeanPose(agreeing_ends);
    it.value = out.value;
    PoseStep(it.pose_before, it.pose_after, &it.step_trans_m, &it.step_rot_deg);
    it.stage = -1;
    out.world_from_camera = it.pose_after;
    out.iterations.push_back(std::move(it));
  }
  out.evaluations = evaluations;
  out.total_ms = total_ms;
  out.initial = initial;
  out.agreeing_starts = agreeing;
  if (!others.empty()) {
    std::sort(others.begin(), others.end());
    const size_t m = others.size();
    out.start_spread_m = m % 2 ? others[m / 2] : 0.5 * (others[m / 2 - 1] + others[m / 2]);
  } else {
    out.start_spread_m = 0;
  }
  if (cancelled) out.stop_reason = StopReason::kCancelled;
  return out;
}

}  // namespace camloc::localize
