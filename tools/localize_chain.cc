// The localizer of `camloc-cli localize`, built from its options (localize_chain.h).
#include "tools/localize_chain.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <utility>

#include "core/io/io_util.h"
#include "core/localize/bundled_chain.h"
#include "core/localize/chain_plan.h"
#include "core/localize/chained_localizer.h"
#include "core/localize/learned_localizer.h"
#include "core/localize/manhattan.h"
#include "core/localize/multi_start.h"
#include "core/localize/nmi_localizer.h"
#include "core/localize/pose_predictor.h"
#include "core/map/manhattan_axes.h"
#include "core/model/pose_net.h"

namespace camloc::cli {
namespace {

// "T,R": two finite numbers separated by a comma, nothing else.
bool ParsePair(const std::string& text, double* first, double* second) {
  const auto fields = io::internal::SplitCsv(text);
  double a = 0, b = 0;
  if (fields.size() != 2 || !io::internal::ParseDouble(fields[0], &a) || !io::internal::ParseDouble(fields[1], &b) ||
      !std::isfinite(a) || !std::isfinite(b))
    return false;
  *first = a;
  *second = b;
  return true;
}

// --nmi-channel, --nmi-steps and --nmi-max-offset into `o` (its other fields kept), checked.
Status SetNmiOptions(const LocalizeArgs& a, bool frame_parallel, localize::NmiLocalizerOptions* o) {
  auto ch = localize::ParseNmiChannel(a.nmi_channel);
  if (!ch.ok()) return Status::Error(ch.message());
  o->channel = *ch;
  if (!a.nmi_steps.empty() && !ParsePair(a.nmi_steps, &o->step_trans_m, &o->step_rot_deg))
    return Status::Error("--nmi-steps: expected T,R (metres, degrees), got '" + a.nmi_steps + "'");
  if (!a.nmi_max_offset.empty() && !ParsePair(a.nmi_max_offset, &o->max_offset_trans_m, &o->max_offset_rot_deg))
    return Status::Error("--nmi-max-offset: expected T,R (metres, degrees), got '" + a.nmi_max_offset + "'");
  o->render.threads = frame_parallel ? 1 : a.threads;
  return o->Check();
}

}  // namespace

Status ApplyBundledChain(LocalizeArgs* a) {
  if (a->chain.empty()) return Status::Ok();
  if (const auto named = localize::BundledChainNamed(a->chain); !named.ok())
    return Status::Error("--chain: " + named.message());
  const std::string prefix = "--chain " + a->chain + ": ";
  if (!a->model.empty() || !a->refine_models.empty() || !a->translation_models.empty() || !a->forward_models.empty())
    return Status::Error(prefix + "the chain sets the models; leave out --model, --refine-model, --translation-model "
                         "and --forward-model (or give those and no --chain)");
  if (a->method != "enforcenet") return Status::Error(prefix + "the bundled chains run --method enforcenet, not " + a->method);
  auto chain = localize::ResolvedBundledChain(a->chain);
  if (!chain.ok()) return Status::Error(prefix + chain.message());
  a->model = chain->first;
  a->refine_models = chain->refine;
  a->translation_models = chain->translation;
  a->forward_models = chain->forward;
  if (!a->refine_iterations_given) a->refine_iterations = chain->refine_iterations;
  if (a->candidates == -1) a->candidates = chain->candidates;
  a->manhattan = true;
  return Status::Ok();
}

Result<std::shared_ptr<const localize::Localizer>> BuildLocalizer(
    const LocalizeArgs& a, std::shared_ptr<const render::DepthRenderer> renderer, const PointCloud& map,
    const std::string& map_path, bool frame_parallel, int frame_threads) {
  using R = Result<std::shared_ptr<const localize::Localizer>>;
  const auto Err = [](const std::string& message) { return R::Error(message); };
  std::shared_ptr<const localize::Localizer> localizer;  // --method nmi: the NMI search
  const bool learned = a.method == "enforcenet" || a.method == "poseregression";
  // The learned chain: its first stage's options and network, the refine stages' networks
  // and options (localize::PlanChain orders the stages and derives their options).
  localize::LearnedLocalizerOptions o;
  std::shared_ptr<const localize::PosePredictor> first_predictor;
  std::vector<std::shared_ptr<const localize::PosePredictor>> refine_predictors;
  localize::ChainShape shape;
  std::optional<localize::CandidateFusion> refine_fusion;
  if (learned) {
    if (a.model.empty()) return Err("--method " + a.method + " needs --model MODEL (a model file written by camloc-cli train)");
    model::SetComputeThreads(frame_threads);
    auto net = model::PoseNet::Load(a.model);
    if (!net.ok()) return Err(net.message());
    if (a.method == "enforcenet" && !net->config().has_value_head())
      return Err(a.model + ": a " + model::ArchitectureName(net->config().arch) +
                  " model has no value head; use --method poseregression");
    o.use_value = a.method == "enforcenet";
    if (a.candidates > 0) o.num_candidates = a.candidates;
    if (a.iterations > 0) o.max_iterations = a.iterations;
    if (a.spread_trans_m >= 0) o.spread_trans_m = a.spread_trans_m;
    if (a.spread_rot_deg >= 0) o.spread_rot_deg = a.spread_rot_deg;
    if (!a.fusion.empty()) {
      auto f = localize::ParseCandidateFusion(a.fusion);
      if (!f.ok()) return Err("--fusion: " + f.message());
      o.fusion = *f;
    }
    o.seed = a.seed;
    o.threads = frame_threads;
    if (frame_parallel) o.render.threads = 1;
    o.correct_rotation = !a.translation_only;
    const Status st = o.Check();
    if (!st.ok()) return Err(st.message());
    first_predictor = std::make_shared<localize::PoseNetPredictor>(std::make_shared<const model::PoseNet>(std::move(*net)));
    if (!a.refine_models.empty()) {
      const size_t n = a.refine_models.size();
      for (const auto& [name, count] : {std::pair<const char*, size_t>{"--refine-iterations", a.refine_iterations.size()},
                                        {"--refine-candidates", a.refine_candidates.size()}})
        if (count != 1 && count != n)
          return Err(std::string(name) + ": expected one value for every --refine-model or one each (" +
                      std::to_string(n) + "), got " + std::to_string(count));
      const auto per_stage = [](const std::vector<int>& v, size_t i) { return v[v.size() == 1 ? 0 : i]; };
      if (!a.refine_fusion.empty()) {
        auto f = localize::ParseCandidateFusion(a.refine_fusion);
        if (!f.ok()) return Err("--refine-fusion: " + f.message());
        refine_fusion = *f;
      }
      for (size_t i = 0; i < n; ++i) {
        auto refine_net = model::PoseNet::Load(a.refine_models[i]);
        if (!refine_net.ok()) return Err("--refine-model: " + refine_net.message());
        refine_predictors.push_back(std::make_shared<localize::PoseNetPredictor>(
            std::make_shared<const model::PoseNet>(std::move(*refine_net))));
        shape.refine.push_back({per_stage(a.refine_iterations, i), per_stage(a.refine_candidates, i)});
      }
    }
  } else if (a.method == "nmi") {
    if (!a.refine_models.empty()) return Err("--refine-model needs a learned --method (enforcenet or poseregression)");
    if (a.nmi_polish) return Err("--nmi-polish needs a learned --method (enforcenet or poseregression)");
    localize::NmiLocalizerOptions no;
    if (a.iterations > 0) no.levels = a.iterations;
    if (const Status st = SetNmiOptions(a, frame_parallel, &no); !st.ok()) return Err(st.message());
    localizer = std::make_shared<const localize::NmiLocalizer>(renderer, no);
  } else if (a.method == "manhattan") {
    if (!a.refine_models.empty()) return Err("--refine-model needs a learned --method (enforcenet or poseregression)");
  } else {
    return Err("--method: expected enforcenet, poseregression, nmi or manhattan, got '" + a.method + "'");
  }
  const char* const kEarlyNeeds =
      "--manhattan-early needs --manhattan and --refine-model (it runs between the first stage and the refine stages)";
  const bool manhattan_stage = a.method == "manhattan" || a.manhattan;
  std::shared_ptr<const localize::Localizer> manhattan;  // the Manhattan stage (run twice by --nmi-polish)
  const bool manhattan_options = a.manhattan_yaw != "auto" || !a.manhattan_sigma_deg.empty() ||
                                 !std::isnan(a.manhattan_min_length_px) || a.manhattan_width != -1 ||
                                 !std::isnan(a.manhattan_length_exponent) ||
                                 !std::isnan(a.manhattan_segment_tolerance_px) ||
                                 !std::isnan(a.manhattan_max_correction_deg) ||
                                 !std::isnan(a.manhattan_narrow_correction_deg) ||
                                 !std::isnan(a.manhattan_wide_turn_penalty) ||
                                 !std::isnan(a.manhattan_refine_sigma_px) || !a.manhattan_lsd_scales.empty();
  if (manhattan_options && !manhattan_stage)
    return Err("the --manhattan-* options need --manhattan (or --method manhattan)");
  if (manhattan_stage) {
    localize::ManhattanOptions mo;
    if (a.manhattan_yaw == "auto") {
      // The directions the map is built along, from its planes.
      const auto axes = map::EstimateManhattanAxes(map);
      if (!axes.ok())
        return Err(map_path + ": the Manhattan stage found no axes in the map: " + axes.message() +
                    "; --manhattan-yaw DEG sets their turn about z by hand");
      mo.axes_yaw_rad = axes->yaw_rad;
      if (!a.quiet)
        std::fprintf(stderr, "Manhattan axes: x and y turned %.3f deg about z (from %d wall patches, %.0f %% on the axes)\n",
                     axes->yaw_rad * 180.0 / M_PI, axes->wall_patches, 100 * axes->inlier_share);
    } else {
      char* end = nullptr;
      const double deg = std::strtod(a.manhattan_yaw.c_str(), &end);
      if (a.manhattan_yaw.empty() || *end != '\0' || !std::isfinite(deg))
        return Err("--manhattan-yaw: expected degrees or auto, got '" + a.manhattan_yaw + "'");
      mo.axes_yaw_rad = deg * M_PI / 180.0;
    }
    if (!a.manhattan_sigma_deg.empty()) mo.sigma_deg = a.manhattan_sigma_deg;
    // NaN = not given; anything else, inf included, goes to the options' check.
    if (!std::isnan(a.manhattan_min_length_px)) mo.min_length_px = a.manhattan_min_length_px;
    if (!std::isnan(a.manhattan_length_exponent)) mo.length_weight_exponent = a.manhattan_length_exponent;
    if (!std::isnan(a.manhattan_segment_tolerance_px)) mo.segment_tolerance_px = a.manhattan_segment_tolerance_px;
    if (!a.manhattan_lsd_scales.empty()) mo.lsd_scales = a.manhattan_lsd_scales;
    if (a.manhattan_width != -1) mo.max_width = a.manhattan_width;
    if (!std::isnan(a.manhattan_max_correction_deg)) mo.max_correction_deg = a.manhattan_max_correction_deg;
    if (!std::isnan(a.manhattan_narrow_correction_deg)) mo.narrow_correction_deg = a.manhattan_narrow_correction_deg;
    if (!std::isnan(a.manhattan_wide_turn_penalty)) mo.wide_turn_penalty = a.manhattan_wide_turn_penalty;
    if (!std::isnan(a.manhattan_refine_sigma_px)) mo.refine_sigma_px = a.manhattan_refine_sigma_px;
    if (const Status st = mo.Check(); !st.ok()) return Err("--manhattan-*: " + st.message());
    manhattan = std::make_shared<const localize::ManhattanLocalizer>(mo);
  }
  if (a.manhattan_early && (!a.manhattan || !learned || a.refine_models.empty())) return Err(kEarlyNeeds);
  if (!a.translation_mirror.empty() && a.translation_models.empty())
    return Err("--translation-mirror needs --translation-model");
  if ((a.translation_shift_px != 0 || !a.translation_shift_pattern.empty()) && a.translation_models.empty())
    return Err("--translation-shift and --translation-shift-pattern need --translation-model");
  if (!a.translation_shift_pattern.empty() && a.translation_shift_px == 0)
    return Err("--translation-shift-pattern needs --translation-shift");
  std::vector<cv::Point> translation_shifts;  // empty: the unshifted input alone
  if (a.translation_shift_px != 0) {
    auto s = localize::ShiftPattern(a.translation_shift_pattern.empty() ? "hv" : a.translation_shift_pattern,
                                    a.translation_shift_px);
    if (!s.ok()) return Err("--translation-shift: " + s.message());
    translation_shifts = std::move(*s);
  }
  const bool nmi_options = !a.nmi_steps.empty() || !a.nmi_max_offset.empty() || a.nmi_levels != -1;
  if (nmi_options && a.method != "nmi" && !a.nmi_polish)
    return Err("--nmi-steps, --nmi-max-offset and --nmi-levels need --method nmi or --nmi-polish");
  if (a.nmi_levels != -1 && a.method == "nmi") return Err("--nmi-levels is --nmi-polish's; --method nmi takes --iterations");
  if (a.nmi_polish && a.translation_models.empty())
    return Err("--nmi-polish needs --translation-model (it runs after the translation stages and repeats the last)");
  if (a.forward_vertical && a.forward_models.empty()) return Err("--forward-vertical needs --forward-model");
  if (!a.forward_models.empty() && a.translation_models.empty())
    return Err("--forward-model needs --translation-model (it runs after the translation stages)");
  if (!a.translation_models.empty() && !learned)
    return Err("--translation-model needs a learned --method (enforcenet or poseregression)");
  // The translation stages' networks, then the forward stages' (the forward translation
  // alone); a file given twice is read once.
  std::vector<std::shared_ptr<const localize::PosePredictor>> translation_predictors, forward_predictors;
  std::map<std::string, std::shared_ptr<const localize::PosePredictor>> by_path;
  for (const auto& [paths, predictors, option] :
       {std::tuple{&a.translation_models, &translation_predictors, "--translation-model: "},
        std::tuple{&a.forward_models, &forward_predictors, "--forward-model: "}}) {
    for (const std::string& path : *paths) {
      auto& predictor = by_path[path];
      if (!predictor) {
        auto net = model::PoseNet::Load(path);
        if (!net.ok()) return Err(option + net.message());
        predictor = localize::MakeTranslationPredictor(std::make_shared<const model::PoseNet>(std::move(*net)),
                                                       /*mirror=*/a.translation_mirror != "off", translation_shifts);
      }
      predictors->push_back(predictor);
    }
  }
  localize::NmiLocalizerOptions polish;  // --nmi-polish: NMI over the six degrees of freedom, in a small region
  if (a.nmi_polish) {
    polish.levels = a.nmi_levels == -1 ? 2 : a.nmi_levels;
    polish.step_trans_m = 0.05;
    polish.step_rot_deg = 0.5;
    polish.max_offset_trans_m = 0.3;
    polish.max_offset_rot_deg = 2;
    if (const Status st = SetNmiOptions(a, frame_parallel, &polish); !st.ok()) return Err("--nmi-polish: " + st.message());
  }

  if (learned) {
    shape.manhattan = a.manhattan;
    shape.manhattan_early = a.manhattan_early;
    shape.translation = static_cast<int>(translation_predictors.size());
    shape.forward = static_cast<int>(forward_predictors.size());
    shape.forward_vertical = a.forward_vertical;
    shape.nmi_polish = a.nmi_polish;
    if (const Status st = shape.Check(); !st.ok()) return Err(st.message());
    localize::ChainStages with;
    with.first = first_predictor;
    with.refine = refine_predictors;
    with.translation = translation_predictors;
    with.forward = forward_predictors;
    with.manhattan = manhattan;
    if (a.nmi_polish) with.nmi = std::make_shared<const localize::NmiLocalizer>(renderer, polish);
    std::vector<localize::PlannedStage> plan = localize::PlanChain(o, shape);
    for (localize::PlannedStage& p : plan) {
      if (p.kind != localize::StageKind::kRefine) continue;
      localize::LearnedLocalizerOptions& ro = p.options;
      ro.correct_rotation = !a.refine_translation_only;
      if (refine_fusion) ro.fusion = *refine_fusion;
      if (a.refine_spread_trans_m >= 0) ro.spread_trans_m = a.refine_spread_trans_m;
      if (a.refine_spread_rot_deg >= 0) ro.spread_rot_deg = a.refine_spread_rot_deg;
      if (Status rs = ro.Check(); !rs.ok())
        return Err("--refine-iterations/--refine-candidates/--refine-spread-* (" +
                    a.refine_models[static_cast<size_t>(p.index)] + "): " + rs.message());
    }
    auto chain = localize::MakeChain(plan, renderer, with);
    if (!chain.ok()) return Err(chain.message());
    localizer = std::move(chain).value();
  } else if (manhattan) {
    // --method nmi --manhattan: NMI then the Manhattan stage; --method manhattan: that alone.
    std::vector<std::shared_ptr<const localize::Localizer>> stages;
    if (localizer) stages.push_back(std::move(localizer));
    stages.push_back(manhattan);
    localizer = std::make_shared<const localize::ChainedLocalizer>(std::move(stages));
  }
  if (a.starts != 1 || a.start_options_given) {
    if (a.starts == 1) return Err("--start-spread, --start-radius and --start-fusion need --starts N (N > 1)");
    if (!localizer) return Err("--starts: no localizer was built to run");
    localize::MultiStartOptions mo;
    mo.starts = a.starts;
    mo.radius_m = a.start_radius_m;
    mo.seed = a.seed;
    auto fusion = localize::ParseStartFusion(a.start_fusion);
    if (!fusion.ok()) return Err("--start-fusion: " + fusion.message());
    mo.fusion = *fusion;
    if (!ParsePair(a.start_spread, &mo.spread_trans_m, &mo.spread_rot_deg))
      return Err("--start-spread: expected T,R (+- metres per axis, +- degrees per angle), got '" + a.start_spread + "'");
    if (const Status st = mo.Check(); !st.ok()) return Err("--starts/--start-spread/--start-radius: " + st.message());
    localizer = std::make_shared<const localize::MultiStartLocalizer>(std::move(localizer), mo);
  }

  return localizer;
}

}  // namespace camloc::cli
