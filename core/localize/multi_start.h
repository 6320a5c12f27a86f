// One localizer run from several starting poses around the initial guess, the estimate
// chosen by the starts' agreement: a guess far off may leave one run metres away, while
// the runs that end at the right place end together.
//
// Start 0 is the initial guess itself; starts 1 .. N-1 are the guess perturbed within
// +-spread (per axis, per angle; seeded by options.seed and the frame index, so a run can
// be repeated exactly). Every start runs the whole inner localizer (a chain, say). The
// estimate is the end pose with the most support, the one that minimises the sum over the
// other ends of min(distance, radius) (translation distance, metres): ends within the
// radius pull it in, ends farther away count the same however far they are. Ties go to
// the lower start index (start 0 first).
//
// The result is the chosen run's (its iterations, value and stop reason), its initial the
// given guess, its evaluations and times summed over all runs; agreeing_starts (ends
// within the radius of the estimate, itself included) and start_spread_m (median distance
// of the other ends from it) say how much the starts agree: a ground-truth-free sign of a
// failure.
#pragma once

#include <cstdint>
#include <memory>

#include "core/localize/localizer.h"

namespace camloc::localize {

enum class StartFusion {
  kChosen,  // the end with the most support
  kMean,    // the mean of the ends that agree with it
};
std::string ToString(StartFusion fusion);  // "chosen", "mean"
Result<StartFusion> ParseStartFusion(const std::string& name);

struct MultiStartOptions {
  int starts = 3;                 // runs in all, the initial guess included (>= 1)
  double spread_trans_m = 0.5;    // +- metres per axis around the guess
  double spread_rot_deg = 5.0;    // +- degrees per angle
  double radius_m = 0.1;          // ends closer than this agree
  uint64_t seed = 1;
  StartFusion fusion = StartFusion::kChosen;
  Status Check() const;
};

class MultiStartLocalizer : public Localizer {
 public:
  // Preconditions: inner non-null, options.Check().
  MultiStartLocalizer(std::shared_ptr<const Localizer> inner, const MultiStartOptions& options);

  // Fails when a run fails (naming the start); a cancel stops after the run under way and
  // chooses among the runs done (stop_reason kCancelled).
  Result<LocalizationResult> Localize(const Frame& frame, const Pose& initial,
                                      Progress* progress = nullptr) const override;
  std::string name() const override;
  const MultiStartOptions& options() const { return options_; }

 private:
  std::shared_ptr<const Localizer> inner_;
  MultiStartOptions options_;
};

}  // namespace camloc::localize
