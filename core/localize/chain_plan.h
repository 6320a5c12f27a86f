// The order of a learned chain's stages and the options of each, in one place: camloc-cli
// localize (tools/localize_chain.cc), camloc-bench-localize and the GUI's localizer
// (app/controllers/localizer_controller.cc) each load their own networks, then build the
// stages this plan lists with MakeChain (MakePlannedStage for one stage), so all three run
// the same chain for the same shape.
//
// The order: the first stage (candidates scored by the value head), [the Manhattan stage,
// with manhattan_early], the refine stages (plain regression), the Manhattan stage, the
// translation stages, the forward stages, [NMI, the Manhattan stage again and the last
// translation stage once more, with nmi_polish]. Every learned stage after the first has
// a refine stage's options derived from the first's (LearnedLocalizerOptions::RefineStage,
// TranslationStage, ForwardStage), its own stage number (its own candidates), and only the
// last learned stage scores its final pose.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/base/status.h"
#include "core/localize/learned_localizer.h"
#include "core/localize/localizer.h"
#include "core/localize/pose_predictor.h"
#include "core/render/depth_renderer.h"

namespace camloc::localize {

struct ChainShape {
  struct Refine {
    int iterations = 1;
    int candidates = 1;  // 1: plain regression
  };
  std::vector<Refine> refine;    // the refine stages, in order
  bool manhattan = false;        // the Manhattan rotation stage after the refine stages
  bool manhattan_early = false;  // the Manhattan stage also right after the first stage
  int translation = 0;           // translation stages after the Manhattan stage
  int forward = 0;               // forward stages after the translation stages
  bool forward_vertical = false; // the forward stages apply the vertical part too
  bool nmi_polish = false;       // NMI, the Manhattan stage again and the last translation stage after them

  // An error naming what is missing: manhattan_early without manhattan or a refine stage;
  // forward or nmi_polish without translation stages; negative counts.
  Status Check() const;
};

enum class StageKind { kFirst, kRefine, kManhattan, kTranslation, kForward, kNmi };

struct PlannedStage {
  StageKind kind = StageKind::kFirst;
  // Among the stages of its kind: the refine stage's or the forward stage's model, the
  // translation stage's number (nmi_polish's last stage repeats the last one's); 0 for the
  // first stage, 1 for the Manhattan stage run again after NMI.
  int index = 0;
  // The learned stages' options (kFirst, kRefine, kTranslation, kForward); the first's as
  // given but for score_final.
  LearnedLocalizerOptions options;
  bool learned() const { return kind != StageKind::kManhattan && kind != StageKind::kNmi; }
};

// The stages of `shape` in order; `first` holds the first stage's options (candidates,
// iterations, fusion, seed, threads, rendering). Precondition: shape.Check() is ok.
std::vector<PlannedStage> PlanChain(const LearnedLocalizerOptions& first, const ChainShape& shape);

// "first", "refine 2", "manhattan", "translation 3", "forward", "nmi": the stage's kind and
// its number among its kind counting from 1 (the number left out for the first of a kind).
std::string PlannedStageName(const PlannedStage& stage);

// What a plan's stages run, by kind: a learned stage takes the predictor of its kind at its
// index (PlannedStage::index), the Manhattan and NMI stages the localizer given.
struct ChainStages {
  std::shared_ptr<const PosePredictor> first;
  std::vector<std::shared_ptr<const PosePredictor>> refine;
  std::vector<std::shared_ptr<const PosePredictor>> translation;
  std::vector<std::shared_ptr<const PosePredictor>> forward;
  std::shared_ptr<const Localizer> manhattan;
  std::shared_ptr<const Localizer> nmi;
};

// The localizer of `stage`: for a learned stage a LearnedLocalizer rendering with
// `renderer` and running its kind's predictor with `options` (the stage's own, or the
// caller's changes of them); otherwise the Manhattan or NMI stage of `with`. An error
// naming the stage when `with` lacks what it runs or `options` fail their Check.
Result<std::shared_ptr<const Localizer>> MakePlannedStage(const PlannedStage& stage,
                                                          const LearnedLocalizerOptions& options,
                                                          const std::shared_ptr<const render::DepthRenderer>& renderer,
                                                          const ChainStages& with);

// Every stage of `plan` with its own options (MakePlannedStage), chained; a plan of one
// stage gives that stage alone.
Result<std::shared_ptr<const Localizer>> MakeChain(const std::vector<PlannedStage>& plan,
                                                   const std::shared_ptr<const render::DepthRenderer>& renderer,
                                                   const ChainStages& with);

}  // namespace camloc::localize
