// Localizers run one after another: each stage starts from the estimate of the one before.
//
// For a coarse-to-fine cascade, e.g. EnforceNet trained on +-0.5 m / +-5 deg, then a second
// network trained on small rotation errors that refines translation (camloc-cli localize
// --refine-model), or a learned localizer followed by the NMI search. The result's
// iterations are those of every stage in order (IterationTrace::stage says whose), its
// value is that of the last stage that reports one (a stage without a value, such as the
// Manhattan rotation stage, keeps the one before: the value of the pose it started from),
// its evaluations and times are summed, and its method is the
// stages' names joined by '+'. A stage that fails fails the whole; a cancelled stage stops
// the chain with what was done (stop_reason kCancelled).
#pragma once

#include <memory>
#include <vector>

#include "core/localize/localizer.h"

namespace camloc::localize {

class ChainedLocalizer : public Localizer {
 public:
  // Preconditions: at least one stage, none null.
  explicit ChainedLocalizer(std::vector<std::shared_ptr<const Localizer>> stages);

  Result<LocalizationResult> Localize(const Frame& frame, const Pose& initial,
                                      Progress* progress = nullptr) const override;
  std::string name() const override;
  const std::vector<std::shared_ptr<const Localizer>>& stages() const { return stages_; }

 private:
  std::vector<std::shared_ptr<const Localizer>> stages_;
};

}  // namespace camloc::localize
