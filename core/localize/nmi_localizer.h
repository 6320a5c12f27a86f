// The classical baseline, no learning: the 6-DoF pose that maximises the normalised mutual
// information (nmi.h) between the grey camera image and the map rendered at that pose,
// found by Nelder–Mead from the initial guess, coarse to fine.
//
// The pose is parameterised around the initial guess P0 as P(x) = P0 * [R(r) | t], x = (t, r):
// t (m) a translation and r (rad) a rotation vector in the camera frame of P0. Level l
// starts a fresh simplex at the best pose so far with steps step_trans_m * shrink^l and
// step_rot_deg * shrink^l, so that the early levels search widely and the later ones
// refine. Each Nelder–Mead update is one trace iteration; its candidates are the simplex
// vertices with their scores.
#pragma once

#include <memory>

#include "core/localize/localizer.h"
#include "core/localize/nelder_mead.h"
#include "core/localize/nmi.h"
#include "core/render/depth_renderer.h"

namespace camloc::localize {

enum class NmiChannel {
  kAuto,        // intensity when the map has it, else depth edges
  kIntensity,   // grey image vs map intensity
  kDepthEdges,  // image gradient magnitude vs inverse-depth gradient magnitude
  kBoth,        // the mean of the two scores
};
std::string ToString(NmiChannel c);  // "auto", "intensity", "depth-edges", "both"
Result<NmiChannel> ParseNmiChannel(const std::string& name);

struct NmiLocalizerOptions {
  NmiChannel channel = NmiChannel::kAuto;
  int bins = 32;
  // Image and map are compared at this width (pixels; the height keeps the aspect ratio).
  // 0 = the camera's own size.
  int compare_width = 240;
  int levels = 3;                // coarse-to-fine restarts, >= 1
  double step_trans_m = 0.4;     // first level's simplex step, metres
  double step_rot_deg = 4.0;     // first level's simplex step, degrees
  double level_shrink = 0.4;     // (0, 1]: step factor from one level to the next
  int max_evaluations_per_level = 150;
  // A level stops when the scores over the simplex differ by less than this ...
  double f_tolerance = 1e-4;
  // ... and its vertices lie within this fraction of the level's steps of the best.
  double x_tolerance_fraction = 0.05;
  int min_pixels = 200;  // fewer map pixels: the pose scores kNmiNoOverlap
  // Search region: poses farther than this from the initial guess (translation norm, m;
  // rotation angle, deg) score kNmiNoOverlap, so that the search cannot wander off to a
  // spurious maximum (e.g. through a wall). 0 = unbounded.
  double max_offset_trans_m = 1.5;
  double max_offset_rot_deg = 15.0;
  // Rendering of the map; intensity is switched on as the channel needs.
  render::RenderOptions render = DefaultRenderOptions();

  static render::RenderOptions DefaultRenderOptions();  // 1-px disk splats
  Status Check() const;
};

class NmiLocalizer : public Localizer {
 public:
  // `renderer` holds the map (world frame). Preconditions: non-null, options.Check().
  explicit NmiLocalizer(std::shared_ptr<const render::DepthRenderer> renderer,
                        const NmiLocalizerOptions& options = {});

  Result<LocalizationResult> Localize(const Frame& frame, const Pose& initial,
                                      Progress* progress = nullptr) const override;
  std::string name() const override { return "nmi"; }

  // The score of one pose (higher is better): what the optimiser maximises. `frame` must
  // pass CheckFrame.
  Result<double> Score(const Frame& frame, const Pose& world_from_camera) const;

  // The channel used for this map (kAuto resolved).
  NmiChannel channel() const { return channel_; }
  const NmiLocalizerOptions& options() const { return options_; }

 private:
  struct Prepared;
  Result<Prepared> Prepare(const Frame& frame) const;
  Result<double> ScorePrepared(const Prepared& p, const Pose& world_from_camera, double* render_ms) const;

  std::shared_ptr<const render::DepthRenderer> renderer_;
  NmiLocalizerOptions options_;
  NmiChannel channel_ = NmiChannel::kIntensity;
  double intensity_min_ = 0, intensity_max_ = 1;
};

}  // namespace camloc::localize
