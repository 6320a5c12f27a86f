// `camloc-cli localize`'s options and the localizer they build (cmd_localize.cc; the
// chain of stages, the Manhattan and NMI options, several starts).
#pragma once

#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/base/status.h"
#include "core/geometry/point_cloud.h"
#include "core/localize/localizer.h"
#include "core/render/depth_renderer.h"

namespace camloc::cli {

struct LocalizeArgs {
  std::string data, map, model, method = "enforcenet", init = "gt-noise", out, trace, frames;
  double trans_noise_m = 0.5, rot_noise_deg = 5.0;
  uint64_t seed = 1;
  int threads = 0;
  std::string parallel = "auto";  // frames, within, or auto: frames unless --init previous
  int candidates = -1, iterations = -1;  // -1: the localizer's defaults
  double spread_trans_m = -1, spread_rot_deg = -1;
  std::string fusion;
  std::string nmi_channel = "auto";
  std::string nmi_steps, nmi_max_offset;  // "T,R"; empty: the defaults (of --method nmi or --nmi-polish)
  bool nmi_polish = false;  // after the translation stages: NMI, the Manhattan stage, the last translation stage
  int nmi_levels = -1;      // --nmi-polish's levels (-1: 2)
  std::vector<std::string> refine_models;  // networks run after the first, in order (plain regression)
  std::vector<int> refine_iterations{2};   // one for every refine stage, or one each
  std::vector<int> refine_candidates{1};   // one for every refine stage, or one each
  std::string refine_fusion;               // empty: as --fusion
  double refine_spread_trans_m = -1, refine_spread_rot_deg = -1;  // < 0: as the first stage
  bool refine_translation_only = false;
  bool quiet = false;
  bool manhattan = false, manhattan_early = false, translation_only = false;
  std::string translation_mirror;  // "" = not given: on
  int translation_shift_px = 0;    // 0: the unshifted input alone
  std::string translation_shift_pattern;  // "" = not given: hv
  // Manhattan stage options; NaN / -1 / empty = not given (ManhattanOptions' defaults).
  std::string manhattan_yaw = "auto";
  double manhattan_min_length_px = std::nan(""), manhattan_length_exponent = std::nan(""),
         manhattan_segment_tolerance_px = std::nan(""),
         manhattan_max_correction_deg = std::nan(""), manhattan_narrow_correction_deg = std::nan(""),
         manhattan_wide_turn_penalty = std::nan(""), manhattan_refine_sigma_px = std::nan("");
  std::vector<double> manhattan_lsd_scales;
  std::vector<double> manhattan_sigma_deg;
  std::vector<std::string> translation_models;
  std::vector<std::string> forward_models;  // after the translation stages: the forward translation alone
  bool forward_vertical = false;  // the forward stages apply the vertical part too
  int manhattan_width = -1;
  int starts = 1;                   // runs from the guess and around it (MultiStartLocalizer)
  std::string start_spread = "0.5,5";
  double start_radius_m = 0.1;
  std::string start_fusion = "chosen";  // --starts: the chosen end, or the mean of those agreeing
  bool start_options_given = false;  // --start-spread, --start-radius or --start-fusion on the command line
  std::string chain;  // --chain NAME: a bundled chain (ApplyBundledChain); empty: none
  bool refine_iterations_given = false;  // --refine-iterations on the command line
};

// --chain: fills `a`'s models and stage options with the bundled chain `a->chain`
// (core/localize/bundled_chain.h), the model files found in the resource folder
// (camloc::ResourceDir). Options the chain does not set (--candidates, --refine-iterations
// given on the command line, --threads, the Manhattan options...) are kept. An error, naming
// the option or the missing file, when --model, --refine-model, --translation-model or
// --forward-model are given too, the method is not enforcenet, or a file is missing.
Status ApplyBundledChain(LocalizeArgs* a);

// The localizer `a` asks for (--method, the refine, Manhattan, translation and NMI-polish
// stages, --starts), rendering `renderer`'s map; `map` (read from `map_path`) gives the
// Manhattan stage its axes. `frame_parallel`: frames run at once, each on one thread;
// `frame_threads`: the threads within a frame (0 = all). The error says which option.
Result<std::shared_ptr<const localize::Localizer>> BuildLocalizer(
    const LocalizeArgs& a, std::shared_ptr<const render::DepthRenderer> renderer, const PointCloud& map,
    const std::string& map_path, bool frame_parallel, int frame_threads);

}  // namespace camloc::cli
