// The learned localizer of EnforceNet (Chen & Wang): iterative pose regression with
// candidate poses scored by the value head.
//
// Each iteration, with the estimate P (world_from_camera):
//   1. candidates c_0 = P and c_j = P * delta_j (j = 1 .. K-1), delta_j uniform within
//      +-spread per translation axis (m) and per angle (deg), drawn from a PoseSampler
//      seeded by options.seed and the frame index (so a run can be repeated exactly);
//   2. the map is rendered at every candidate at the network's input size
//      (PinholeCamera::Rescaled), and the network sees all of them in one batch with the
//      frame's image;
//   3. the candidate with the highest value V is chosen (c_0 when the value is not used),
//      and the estimate moves to c_best * dP_best (P_i = P_d * dP); or (options.fusion)
//      to the mean of every c_j * dP_j, plain or weighted by the values;
//   4. the spread shrinks by spread_shrink; the loop stops when the update moved less than
//      stop_trans_m and turned less than stop_rot_deg, or after max_iterations.
// K = 1 (or a network without value head, or use_value = false, with fusion kBest) is
// plain iterative regression, the way PoseRegression models are used.
#pragma once

#include <cstdint>
#include <memory>

#include "core/localize/localizer.h"
#include "core/localize/pose_predictor.h"
#include "core/render/depth_renderer.h"

namespace camloc::localize {

// How an iteration turns its candidates into the next estimate.
enum class CandidateFusion {
  kBest,           // the corrected pose of the candidate with the highest value (EnforceNet)
  kMean,           // the mean of all candidates' corrected poses (no value needed)
  kValueWeighted,  // their mean weighted by exp((V_j - V_max) / value_temperature)
};
std::string ToString(CandidateFusion f);  // "best", "mean", "weighted"
Result<CandidateFusion> ParseCandidateFusion(const std::string& name);

struct LearnedLocalizerOptions {
  // Poses the network sees per iteration, the current estimate included (>= 1).
  int num_candidates = 4;
  CandidateFusion fusion = CandidateFusion::kBest;
  double value_temperature = 1.0;  // kValueWeighted, in units of V (> 0)
  int max_iterations = 3;  // >= 1
  // Stop when an update moves less than this (m) and turns less than this (deg).
  double stop_trans_m = 0.01;
  double stop_rot_deg = 0.1;
  // Half-width of the candidate distribution in the first iteration, per axis.
  double spread_trans_m = 0.25;  // metres
  double spread_rot_deg = 2.5;   // degrees
  double spread_shrink = 0.5;    // (0, 1]: spread factor from one iteration to the next
  // Choose candidates by the value head (ignored when the predictor has none: then only
  // the current estimate is evaluated).
  bool use_value = true;
  // Render the final estimate once more to give it its own value (one extra network pass).
  bool score_final = true;
  // false: a candidate is corrected by the predicted translation only, its rotation kept
  // (for a stage trained for translation, whose rotation output is weighted little).
  bool correct_rotation = true;
  // With correct_rotation false: only the forward (camera z) part of the predicted
  // translation is applied, the sideways and vertical parts dropped (a stage that sees the
  // forward error best but whose sideways estimate is worse than the stages before it:
  // docs/accuracy.md "A 640x480 forward stage"). Check() refuses it with correct_rotation.
  bool forward_only = false;
  // With forward_only: the vertical (camera y) part is applied too, only the sideways part
  // dropped (camloc-cli localize --forward-vertical; docs/accuracy.md "A 640x480 forward stage").
  bool forward_vertical = false;
  uint64_t seed = 1;
  // Rendering of the depth images the network sees (size: the network's input size).
  // Keep it as the training pairs were rendered (core/dataset/pair_sampler.h). The splat
  // radius and the intensity image are the model's (PosePredictor), not taken from here.
  render::RenderOptions render = DefaultRenderOptions();
  int threads = 0;  // threads rendering the candidates (0 = all hardware threads)

  // As the training pairs: occlusion filter on, 5-px window, one pixel per point.
  static render::RenderOptions DefaultRenderOptions();
  Status Check() const;
  // K candidates actually evaluated per iteration with a predictor that has (or lacks) a
  // value head.
  int EffectiveCandidates(bool predictor_has_value) const;
  // The options of a refine stage run after a localizer with these options (camloc-cli
  // localize --refine-model, the GUI's Refine): the same rendering, threads, fusion and stop
  // thresholds; `iterations` iterations of `candidates` poses (1: plain regression); the
  // value used when the refine model has one, and the final estimate scored (the chain's
  // value); other candidates than this stage's. The stage before it need not score its
  // final estimate (score_final = false): the refine stage evaluates that pose first.
  // In a cascade of refine stages, `stage` (0, 1, ...) gives each its own candidates and
  // only the `last` scores its final estimate.
  LearnedLocalizerOptions RefineStage(int iterations, int candidates = 1, int stage = 0, bool last = true) const;
  // A translation stage (camloc-cli localize --translation-model, the GUI's stage after the
  // Manhattan stage): RefineStage(1, 1, stage, last) that applies only the predicted
  // translation (correct_rotation = false), so the rotation of the stage before stays.
  LearnedLocalizerOptions TranslationStage(int stage, bool last = true) const;
  // A forward stage (camloc-cli localize --forward-model, the GUI's stage after the
  // translation stages): TranslationStage(stage, last) that applies only the forward part
  // of the predicted translation (forward_only = true).
  // With `vertical` its vertical part too (forward_vertical).
  LearnedLocalizerOptions ForwardStage(int stage, bool last = true, bool vertical = false) const;
};

class LearnedLocalizer : public Localizer {
 public:
  // `renderer` holds the map (world frame). Preconditions: non-null arguments, options.Check().
  LearnedLocalizer(std::shared_ptr<const render::DepthRenderer> renderer,
                   std::shared_ptr<const PosePredictor> predictor,
                   const LearnedLocalizerOptions& options = {});

  Result<LocalizationResult> Localize(const Frame& frame, const Pose& initial,
                                      Progress* progress = nullptr) const override;
  std::string name() const override { return predictor_->name(); }
  const LearnedLocalizerOptions& options() const { return options_; }

 private:
  std::shared_ptr<const render::DepthRenderer> renderer_;
  std::shared_ptr<const PosePredictor> predictor_;
  LearnedLocalizerOptions options_;
};

// Seed of the candidate sampler for a frame: a mix of the options' seed and the index.
uint64_t FrameSeed(uint64_t seed, int64_t frame_index);

}  // namespace camloc::localize
