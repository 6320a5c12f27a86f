// The order of a learned chain's stages and the options of each, in one place: camloc-cli
// localize (tools/localize_chain.cc), camloc-bench-localize and the GUI's localizer
// (app/controllers/localizer_controller.cc) each load their own networks, then build the
// stages this plan lists, so all three run the same chain for the same shape.
//
// The order: the first stage (candidates scored by the value head), [the Manhattan stage,
// with manhattan_early], the refine stages (plain regression), the Manhattan stage, the
// translation stages, the forward stages, [NMI, the Manhattan stage again and the last
// translation stage once more, with nmi_polish]. Every learned stage after the first has
// a refine stage's options derived from the first's (LearnedLocalizerOptions::RefineStage,
// TranslationStage, ForwardStage), its own stage number (its own candidates), and only the
// last learned stage scores its final pose.
#pragma once

#include <string>
#include <vector>

#include "core/base/status.h"
#include "core/localize/learned_localizer.h"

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

}  // namespace camloc::localize
