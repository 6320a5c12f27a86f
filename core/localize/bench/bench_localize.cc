// camloc-bench-localize: time per frame of the learned localizer at its default settings,
// on the synthetic box room (core/localize/synthetic_room.h) with a freshly initialised
// EnforceNet (or the model given with --model), optionally followed by a refine stage
// (--refine-model, plain regression, as camloc-cli localize). Prints the settings, then
//   summary median_ms=<x> p95_ms=<y>
// as the last line.
//
//   camloc-bench-localize [--frames N] [--model MODEL] [--candidates K] [--iterations I]
//                         [--threads T] [--refine-model MODEL2 [--refine-iterations N]]
//                         [--manhattan] [--translation-model MODEL3 [--translation-mirror on|off]]
//                         [--forward-model MODEL4] [--chain default|far|side|side-far]
// (--refine-model may be repeated: one stage each, --refine-iterations for every one;
// --manhattan adds the Manhattan rotation stage last, as camloc-cli localize --manhattan;
// --translation-model adds a translation stage after it, averaged over the mirror image
// unless --translation-mirror off; --forward-model a forward stage after those (the
// forward translation alone). Both may be repeated, a stage each. --chain NAME builds
// the bundled chain of that name (core/localize/bundled_chain.h: the stages and models
// camloc-cli localize --chain NAME runs) from the resource folder's models, in place of
// the model options; --candidates and --refine-iterations still apply.)
//
// --throughput [--rounds R] times a sequence instead: the same frames localized one at a
// time on T threads (camloc-cli localize --parallel within), then T at once on one thread
// each (--parallel frames, the default), alternating over R rounds (default 3); it prints
// frames a second of each round and, as the last line,
//   summary within_fps=<x> frames_fps=<y> ratio=<y/x>
// (medians over the rounds), and how far the two ways' estimates lie apart.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/base/openmp_wait.h"
#include "core/base/parallel.h"
#include "core/base/timer.h"
#include "core/geometry/perturb.h"
#include "core/localize/bundled_chain.h"
#include "core/localize/chain_plan.h"
#include "core/localize/learned_localizer.h"
#include "core/localize/manhattan.h"
#include "core/localize/sequence.h"
#include "core/localize/synthetic_room.h"
#include "core/map/manhattan_axes.h"
#include "core/model/pose_net.h"

using namespace camloc;

namespace {
double Quantile(std::vector<double> v, double q) {  // linear, as numpy.percentile
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const size_t i = static_cast<size_t>(pos);
  const double f = pos - i;
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}
}  // namespace

int main(int argc, char** argv) {
  // As camloc-cli and the GUI run (GOMP_SPINCOUNT=300000 measures libgomp's default).
  RestartWithShortOpenMpSpin(argv);
  int frames = 40, threads = 0;
  std::string model_path;
  std::vector<std::string> refine_paths, translation_paths, forward_paths;
  std::vector<int> refine_iterations{1};  // one for every refine stage, or one each (--chain)
  bool manhattan = false, throughput = false, candidates_given = false, refine_iterations_given = false;
  int rounds = 3;
  std::string translation_mirror = "on", chain_name;
  localize::LearnedLocalizerOptions options;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "error: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--frames") frames = std::atoi(next());
    else if (a == "--model") model_path = next();
    else if (a == "--candidates") options.num_candidates = std::atoi(next()), candidates_given = true;
    else if (a == "--iterations") options.max_iterations = std::atoi(next());
    else if (a == "--threads") threads = std::atoi(next());
    else if (a == "--refine-model") refine_paths.push_back(next());
    else if (a == "--refine-iterations") refine_iterations = {std::atoi(next())}, refine_iterations_given = true;
    else if (a == "--manhattan") manhattan = true;
    else if (a == "--translation-model") translation_paths.push_back(next());
    else if (a == "--forward-model") forward_paths.push_back(next());
    else if (a == "--chain") chain_name = next();
    else if (a == "--translation-mirror") translation_mirror = next();
    else if (a == "--throughput") throughput = true;
    else if (a == "--rounds") rounds = std::atoi(next());
    else {
      std::fprintf(stderr, "usage: camloc-bench-localize [--frames N] [--model MODEL] [--candidates K] "
                           "[--iterations I] [--threads T] [--refine-model MODEL2 [--refine-iterations N]] "
                           "[--manhattan] [--translation-model MODEL3 [--translation-mirror on|off]] "
                           "[--forward-model MODEL4] [--chain default|far|side|side-far] "
                           "[--throughput [--rounds R]]\n");
      return 2;
    }
  }
  if (translation_mirror != "on" && translation_mirror != "off") {
    std::fprintf(stderr, "error: --translation-mirror: expected on or off, got '%s'\n", translation_mirror.c_str());
    return 2;
  }
  if (!chain_name.empty()) {
    if (!model_path.empty() || !refine_paths.empty() || !translation_paths.empty() || !forward_paths.empty() ||
        manhattan) {
      std::fprintf(stderr, "error: --chain %s sets the models and stages; leave out --model, --refine-model, "
                           "--manhattan, --translation-model and --forward-model\n", chain_name.c_str());
      return 2;
    }
    const auto chain = localize::ResolvedBundledChain(chain_name);
    if (!chain.ok()) {
      std::fprintf(stderr, "error: --chain: %s\n", chain.message().c_str());
      return 2;
    }
    model_path = chain->first;
    refine_paths = chain->refine;
    translation_paths = chain->translation;
    forward_paths = chain->forward;
    if (!refine_iterations_given) refine_iterations = chain->refine_iterations;
    if (!candidates_given && chain->candidates > 0) options.num_candidates = chain->candidates;
    manhattan = true;
  }
  if (refine_iterations.size() != 1 && refine_iterations.size() != refine_paths.size()) {
    std::fprintf(stderr, "error: --refine-iterations: one for every refine stage or one each\n");
    return 2;
  }
  const auto refine_iterations_of = [&](size_t i) { return refine_iterations[refine_iterations.size() == 1 ? 0 : i]; };
  if (!forward_paths.empty() && translation_paths.empty()) {
    std::fprintf(stderr, "error: --forward-model needs --translation-model (it runs after the translation stages)\n");
    return 2;
  }
  if (frames < 1) frames = 1;
  if (rounds < 1) rounds = 1;
  const Status st = options.Check();
  if (!st.ok()) {
    std::fprintf(stderr, "error: %s\n", st.message().c_str());
    return 2;
  }
  model::SetComputeThreads(threads);

  Result<model::PoseNet> net = model_path.empty() ? model::PoseNet::Create(model::ModelConfig{})
                                                  : model::PoseNet::Load(model_path);
  if (!net.ok()) {
    std::fprintf(stderr, "error: %s\n", net.message().c_str());
    return 1;
  }
  auto predictor = std::make_shared<localize::PoseNetPredictor>(
      std::make_shared<const model::PoseNet>(std::move(net).value()));
  const PointCloud room = localize::MakeSyntheticRoom();
  auto renderer = std::make_shared<const render::DepthRenderer>(room);
  std::vector<std::shared_ptr<const model::PoseNet>> refine_nets;
  for (const std::string& path : refine_paths) {
    auto refine_net = model::PoseNet::Load(path);
    if (!refine_net.ok()) {
      std::fprintf(stderr, "error: --refine-model: %s\n", refine_net.message().c_str());
      return 1;
    }
    refine_nets.push_back(std::make_shared<const model::PoseNet>(std::move(*refine_net)));
  }
  // The translation stages, then the forward stages; a file given twice is read once.
  std::vector<std::pair<std::string, bool>> late_stages;  // path, forward only
  for (const std::string& path : translation_paths) late_stages.emplace_back(path, false);
  for (const std::string& path : forward_paths) late_stages.emplace_back(path, true);
  std::map<std::string, std::shared_ptr<const localize::PosePredictor>> late_predictors;
  for (const auto& [path, forward] : late_stages) {
    if (late_predictors.count(path)) continue;
    auto net3 = model::PoseNet::Load(path);
    if (!net3.ok()) {
      std::fprintf(stderr, "error: %s: %s\n", forward ? "--forward-model" : "--translation-model", net3.message().c_str());
      return 1;
    }
    late_predictors[path] = localize::MakeTranslationPredictor(std::make_shared<const model::PoseNet>(std::move(*net3)),
                                                               /*mirror=*/translation_mirror == "on");
  }
  // The Manhattan stage, the room's axes found from its planes as camloc-cli localize
  // finds a map's.
  std::shared_ptr<const localize::Localizer> manhattan_stage;
  double axes_yaw_deg = 0;
  if (manhattan) {
    const auto axes = map::EstimateManhattanAxes(room);
    if (!axes.ok()) {
      std::fprintf(stderr, "error: the Manhattan stage found no axes in the room: %s\n", axes.message().c_str());
      return 1;
    }
    localize::ManhattanOptions mo;
    mo.axes_yaw_rad = axes->yaw_rad;
    axes_yaw_deg = axes->yaw_rad * 180.0 / M_PI;
    if (std::abs(axes_yaw_deg) < 5e-4) axes_yaw_deg = 0;  // not -0.000
    manhattan_stage = std::make_shared<const localize::ManhattanLocalizer>(mo);
  }
  localize::ChainShape shape;
  for (size_t i = 0; i < refine_paths.size(); ++i) shape.refine.push_back({refine_iterations_of(i), 1});
  shape.manhattan = manhattan;
  shape.translation = static_cast<int>(translation_paths.size());
  shape.forward = static_cast<int>(forward_paths.size());
  if (const Status ss = shape.Check(); !ss.ok()) {
    std::fprintf(stderr, "error: %s\n", ss.message().c_str());
    return 2;
  }
  // What the stages run (localize::MakeChain picks each stage's network by its kind and number).
  localize::ChainStages with;
  with.first = predictor;
  for (const auto& net : refine_nets) with.refine.push_back(std::make_shared<const localize::PoseNetPredictor>(net));
  for (const std::string& path : translation_paths) with.translation.push_back(late_predictors.at(path));
  for (const std::string& path : forward_paths) with.forward.push_back(late_predictors.at(path));
  with.manhattan = manhattan_stage;
  // The chain (localize::PlanChain, as camloc-cli localize builds it), its learned stages
  // rendering and running the network on `stage_threads` threads (1: one frame's stages
  // all on the calling thread). nullptr after an error.
  const auto build = [&](int stage_threads) -> std::shared_ptr<const localize::Localizer> {
    localize::LearnedLocalizerOptions o = options;
    o.threads = stage_threads;
    if (stage_threads == 1) o.render.threads = 1;
    auto chain = localize::MakeChain(localize::PlanChain(o, shape), renderer, with);
    if (!chain.ok()) {
      std::fprintf(stderr, "error: %s\n", chain.message().c_str());
      return nullptr;
    }
    return std::move(chain).value();
  };
  const std::shared_ptr<const localize::Localizer> localizer = build(threads);
  if (!localizer) return 2;
  const PinholeCamera camera = localize::RoomCameraIntrinsics();
  // A frame of the room seen from a random pose, and its guess within +-0.5 m / +-5 deg;
  // false after a failed render.
  const auto room_frame = [&](PoseSampler& s, int f, localize::Frame* frame, Pose* guess) {
    const Pose gt = localize::RoomCamera({s.Uniform(2.5, 5.5), s.Uniform(2, 4), s.Uniform(1.2, 1.8)},
                                         s.Uniform(-3.14159, 3.14159));
    auto image = localize::RenderRoomImage(*renderer, camera, gt);
    if (!image.ok()) {
      std::fprintf(stderr, "error: %s\n", image.message().c_str());
      return false;
    }
    *frame = {*image, camera, f, 0.0};
    *guess = s.Perturb(gt, PerturbationRange::Paper());
    return true;
  };
  const auto print_settings = [&] {
    std::printf("model %s (%s, %dx%d, %lld parameters)\n", model_path.empty() ? "random-init" : model_path.c_str(),
                predictor->name().c_str(), predictor->input_width(), predictor->input_height(),
                static_cast<long long>(predictor->net().parameter_count()));
    std::printf("map synthetic room, %zu points; image %dx%d\n", room.size(), camera.width, camera.height);
    std::printf("settings K=%d iterations=%d spread=%.2fm/%.1fdeg shrink=%.2f threads=%d (hardware %d)\n",
                options.num_candidates, options.max_iterations, options.spread_trans_m, options.spread_rot_deg,
                options.spread_shrink, threads, HardwareThreads());
    if (!chain_name.empty()) std::printf("chain %s (camloc-cli localize --chain %s)\n", chain_name.c_str(), chain_name.c_str());
    for (size_t i = 0; i < refine_paths.size(); ++i)
      std::printf("refine stage %s: %d iterations, plain regression\n", refine_paths[i].c_str(), refine_iterations_of(i));
    if (manhattan)
      std::printf("manhattan stage: rotation from the image's line segments, the room's axes turned %.3f deg\n",
                  axes_yaw_deg);
    for (const auto& [path, forward] : late_stages)
      std::printf("%s stage %s: 1 iteration, %s only, mirror averaging %s\n", forward ? "forward" : "translation",
                  path.c_str(), forward ? "forward translation" : "translation", translation_mirror.c_str());
  };

  if (throughput) {
    // The same frames and guesses both ways.
    const int workers = threads > 0 ? threads : HardwareThreads();
    const std::shared_ptr<const localize::Localizer> one_thread = build(1);
    if (!one_thread) return 2;
    PoseSampler ts(7);
    std::vector<localize::Frame> seq;
    std::vector<Pose> guesses;
    for (int f = 0; f < frames; ++f) {
      localize::Frame frame;
      Pose guess;
      if (!room_frame(ts, f, &frame, &guess)) return 1;
      seq.push_back(std::move(frame));
      guesses.push_back(guess);
    }
    const auto load = [&](int i) -> Result<localize::Frame> { return seq[static_cast<size_t>(i)]; };
    const auto guess = [&](int i) -> Result<Pose> { return guesses[static_cast<size_t>(i)]; };
    localize::SequenceOptions within, at_once;
    at_once.workers = workers;
    // One way's pass over the first n frames: frames a second, or < 0 after a failure.
    const auto pass = [&](const localize::Localizer& loc, const localize::SequenceOptions& so, int compute_threads,
                          int n, localize::SequenceRun* run) {
      model::SetComputeThreads(compute_threads);
      const Timer t;
      *run = localize::LocalizeSequence(loc, 0, n, load, guess, so);
      const double s = t.Seconds();
      if (!run->failure.empty()) {
        std::fprintf(stderr, "error: %s\n", run->failure.c_str());
        return -1.0;
      }
      return n / s;
    };
    localize::SequenceRun a, b;
    const int warmup = std::min(frames, 3);
    if (pass(*localizer, within, threads, warmup, &a) < 0 || pass(*one_thread, at_once, 1, warmup, &b) < 0) return 1;
    print_settings();
    std::printf("throughput: %d frames; within: one at a time on %d threads; frames: %d at once, one thread each\n",
                frames, workers, workers);
    std::vector<double> within_fps, frames_fps;
    for (int r = 0; r < rounds; ++r) {
      const double w = pass(*localizer, within, threads, frames, &a);
      const double f = pass(*one_thread, at_once, 1, frames, &b);
      if (w < 0 || f < 0) return 1;
      within_fps.push_back(w);
      frames_fps.push_back(f);
      std::printf("round %d: within %.2f frames/s, frames %.2f frames/s\n", r + 1, w, f);
    }
    double max_m = 0, max_deg = 0;
    for (size_t k = 0; k < a.done.size() && k < b.done.size(); ++k) {
      double dt = 0, dr = 0;
      localize::PoseStep(a.done[k].result.world_from_camera, b.done[k].result.world_from_camera, &dt, &dr);
      max_m = std::max(max_m, dt);
      max_deg = std::max(max_deg, dr);
    }
    std::printf("estimates of the two ways apart by at most %.3g m, %.3g deg\n", max_m, max_deg);
    const double wm = Quantile(within_fps, 0.5), fm = Quantile(frames_fps, 0.5);
    std::printf("summary within_fps=%.3f frames_fps=%.3f ratio=%.3f\n", wm, fm, fm / wm);
    return 0;
  }

  PoseSampler sampler(7);
  std::vector<double> ms, render_ms, predict_ms, iterations;
  int failures = 0;
  const int warmup = 3;
  for (int f = 0; f < frames + warmup; ++f) {
    localize::Frame frame;
    Pose initial;
    if (!room_frame(sampler, f, &frame, &initial)) return 1;
    const Timer t;
    auto r = localizer->Localize(frame, initial);
    const double elapsed = t.Millis();
    if (!r.ok()) {
      ++failures;
      std::fprintf(stderr, "frame %d: %s\n", f, r.message().c_str());
      continue;
    }
    if (f < warmup) continue;
    ms.push_back(elapsed);
    double rm = 0, pm = 0;
    for (const auto& it : r->iterations) {
      rm += it.render_ms;
      pm += it.predict_ms;
    }
    render_ms.push_back(rm);
    predict_ms.push_back(pm);
    iterations.push_back(static_cast<double>(r->iterations.size()));
  }
  if (ms.empty()) {
    std::fprintf(stderr, "error: every frame failed\n");
    return 1;
  }
  print_settings();
  std::printf("frames %zu (after %d warm-up), failures %d\n", ms.size(), warmup, failures);
  std::printf("per frame (median): %.1f iterations, rendering %.2f ms, network %.2f ms\n", Quantile(iterations, 0.5),
              Quantile(render_ms, 0.5), Quantile(predict_ms, 0.5));
  std::printf("summary median_ms=%.2f p95_ms=%.2f\n", Quantile(ms, 0.5), Quantile(ms, 0.95));
  return 0;
}
