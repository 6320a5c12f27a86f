#include "core/localize/chain_plan.h"

#include "core/localize/chained_localizer.h"

namespace camloc::localize {

Status ChainShape::Check() const {
  for (const Refine& r : refine)
    if (r.iterations < 1 || r.candidates < 1)
      return Status::Error("a refine stage needs at least one iteration and one candidate");
  if (translation < 0 || forward < 0) return Status::Error("negative number of translation or forward stages");
  if (manhattan_early && (!manhattan || refine.empty()))
    return Status::Error("the early Manhattan stage needs the Manhattan stage and a refine stage");
  if (forward > 0 && translation == 0) return Status::Error("the forward stages need translation stages before them");
  if (nmi_polish && translation == 0)
    return Status::Error("the NMI polish needs translation stages (it repeats the last)");
  return Status::Ok();
}

std::vector<PlannedStage> PlanChain(const LearnedLocalizerOptions& first, const ChainShape& shape) {
  std::vector<PlannedStage> plan;
  const int num_refine = static_cast<int>(shape.refine.size());
  const int num_late = shape.translation + shape.forward;
  PlannedStage f;
  f.kind = StageKind::kFirst;
  f.options = first;
  // A later learned stage evaluates the pose this one ends at anyway.
  f.options.score_final = num_refine == 0 && num_late == 0;
  plan.push_back(f);
  PlannedStage manhattan;
  manhattan.kind = StageKind::kManhattan;
  if (shape.manhattan_early) plan.push_back(manhattan);
  for (int i = 0; i < num_refine; ++i) {
    PlannedStage r;
    r.kind = StageKind::kRefine;
    r.index = i;
    r.options = first.RefineStage(shape.refine[static_cast<size_t>(i)].iterations,
                                  shape.refine[static_cast<size_t>(i)].candidates, i,
                                  /*last=*/i + 1 == num_refine && num_late == 0);
    plan.push_back(r);
  }
  if (shape.manhattan) plan.push_back(manhattan);
  for (int k = 0; k < num_late; ++k) {
    PlannedStage s;
    const bool forward = k >= shape.translation;
    s.kind = forward ? StageKind::kForward : StageKind::kTranslation;
    s.index = forward ? k - shape.translation : k;
    const int stage = num_refine + k;
    const bool last = k + 1 == num_late && !shape.nmi_polish;
    s.options = forward ? first.ForwardStage(stage, last, shape.forward_vertical) : first.TranslationStage(stage, last);
    plan.push_back(s);
  }
  if (shape.nmi_polish) {
    PlannedStage nmi;
    nmi.kind = StageKind::kNmi;
    plan.push_back(nmi);
    if (shape.manhattan) {
      PlannedStage again = manhattan;
      again.index = 1;
      plan.push_back(again);
    }
    PlannedStage t;
    t.kind = StageKind::kTranslation;
    t.index = shape.translation - 1;
    t.options = first.TranslationStage(num_refine + num_late, /*last=*/true);
    plan.push_back(t);
  }
  return plan;
}

std::string PlannedStageName(const PlannedStage& stage) {
  const auto numbered = [&stage](const char* name) {
    return stage.index == 0 ? std::string(name) : std::string(name) + " " + std::to_string(stage.index + 1);
  };
  switch (stage.kind) {
    case StageKind::kFirst: return "first";
    case StageKind::kRefine: return numbered("refine");
    case StageKind::kManhattan: return numbered("manhattan");
    case StageKind::kTranslation: return numbered("translation");
    case StageKind::kForward: return numbered("forward");
    case StageKind::kNmi: return "nmi";
  }
  return "?";
}

Result<std::shared_ptr<const Localizer>> MakePlannedStage(const PlannedStage& stage,
                                                          const LearnedLocalizerOptions& options,
                                                          const std::shared_ptr<const render::DepthRenderer>& renderer,
                                                          const ChainStages& with) {
  using R = Result<std::shared_ptr<const Localizer>>;
  const std::string name = PlannedStageName(stage);
  if (!stage.learned()) {
    const std::shared_ptr<const Localizer>& given = stage.kind == StageKind::kManhattan ? with.manhattan : with.nmi;
    if (!given) return R::Error("the " + name + " stage was not given");
    return given;
  }
  const auto pick = [&stage](const std::vector<std::shared_ptr<const PosePredictor>>& of) {
    const size_t k = static_cast<size_t>(stage.index);
    return stage.index >= 0 && k < of.size() ? of[k] : nullptr;
  };
  std::shared_ptr<const PosePredictor> predictor;
  switch (stage.kind) {
    case StageKind::kFirst: predictor = with.first; break;
    case StageKind::kRefine: predictor = pick(with.refine); break;
    case StageKind::kTranslation: predictor = pick(with.translation); break;
    case StageKind::kForward: predictor = pick(with.forward); break;
    case StageKind::kManhattan:
    case StageKind::kNmi: break;  // not learned: returned above
  }
  if (!predictor || !renderer) return R::Error("the " + name + " stage has no network or no map");
  if (const Status st = options.Check(); !st.ok()) return R::Error(name + " stage: " + st.message());
  return std::shared_ptr<const Localizer>(std::make_shared<const LearnedLocalizer>(renderer, predictor, options));
}

Result<std::shared_ptr<const Localizer>> MakeChain(const std::vector<PlannedStage>& plan,
                                                   const std::shared_ptr<const render::DepthRenderer>& renderer,
                                                   const ChainStages& with) {
  std::vector<std::shared_ptr<const Localizer>> stages;
  for (const PlannedStage& p : plan) {
    auto stage = MakePlannedStage(p, p.options, renderer, with);
    if (!stage.ok()) return stage.status();
    stages.push_back(std::move(stage).value());
  }
  if (stages.empty()) return Result<std::shared_ptr<const Localizer>>::Error("an empty chain");
  if (stages.size() == 1) return stages.front();
  return std::shared_ptr<const Localizer>(std::make_shared<const ChainedLocalizer>(std::move(stages)));
}

}  // namespace camloc::localize
