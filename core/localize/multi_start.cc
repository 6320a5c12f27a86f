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
  std::vector<size_t> agree;  // the chosen end and the ends within the radius of it, in run order
  int evaluations = 0;
  double total_ms = 0;
  for (size_t j = 0; j < n; ++j) {
    evaluations += runs[j].evaluations;
    total_ms += runs[j].total_ms;
    if (j != best) others.push_back(distance(best, j));
    if (j == best || others.back() < options_.radius_m) agree.push_back(j);
  }
  // kMean: one more iteration, from the chosen end to the mean of the agreeing ends.
  IterationTrace fused;
  if (options_.fusion == StartFusion::kMean) {
    fused.pose_before = runs[best].world_from_camera;
    std::vector<Pose> ends;
    for (size_t j : agree) {
      CandidateTrace c;
      c.world_from_camera = c.corrected = runs[j].world_from_camera;
      c.value = runs[j].value;
      if (j == best) fused.chosen = static_cast<int>(fused.candidates.size());
      fused.candidates.push_back(c);
      ends.push_back(c.world_from_camera);
    }
    fused.pose_after = MeanPose(ends);
    fused.value = runs[best].value;
    PoseStep(fused.pose_before, fused.pose_after, &fused.step_trans_m, &fused.step_rot_deg);
    fused.stage = -1;
  }
  LocalizationResult out = std::move(runs[best]);
  if (options_.fusion == StartFusion::kMean) {
    out.world_from_camera = fused.pose_after;
    out.iterations.push_back(std::move(fused));
  }
  out.evaluations = evaluations;
  out.total_ms = total_ms;
  out.initial = initial;
  out.agreeing_starts = static_cast<int>(agree.size());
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
