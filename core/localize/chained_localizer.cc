#include "core/localize/chained_localizer.h"

#include <utility>

namespace camloc::localize {

ChainedLocalizer::ChainedLocalizer(std::vector<std::shared_ptr<const Localizer>> stages)
    : stages_(std::move(stages)) {
  CAMLOC_CHECK(!stages_.empty(), "a chained localizer needs at least one stage");
  for (const auto& s : stages_) CAMLOC_CHECK(s != nullptr, "a chained localizer's stage is null");
}

std::string ChainedLocalizer::name() const {
  std::string n;
  for (const auto& s : stages_) n += (n.empty() ? "" : "+") + s->name();
  return n;
}

Result<LocalizationResult> ChainedLocalizer::Localize(const Frame& frame, const Pose& initial,
                                                      Progress* progress) const {
  LocalizationResult out;
  out.method = name();
  out.initial = initial;
  out.world_from_camera = initial;
  Pose start = initial;
  for (size_t i = 0; i < stages_.size(); ++i) {
    auto r = stages_[i]->Localize(frame, start, progress);
    if (!r.ok()) {
      return stages_.size() == 1 ? r
                                 : Result<LocalizationResult>::Error("stage " + std::to_string(i + 1) + " (" +
                                                                     stages_[i]->name() + "): " + r.message());
    }
    for (auto& it : r->iterations) {
      it.stage = static_cast<int>(i);
      out.iterations.push_back(std::move(it));
    }
    out.world_from_camera = r->world_from_camera;
    if (r->has_value() || i == 0) out.value = r->value;  // a stage without a value keeps the one before
    out.stop_reason = r->stop_reason;
    out.evaluations += r->evaluations;
    out.total_ms += r->total_ms;
    start = r->world_from_camera;
    if (r->stop_reason == StopReason::kCancelled) break;
  }
  return out;
}

}  // namespace camloc::localize
