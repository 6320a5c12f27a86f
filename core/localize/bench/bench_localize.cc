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
// (--refine-model may be repeated: one stage each, --refine-iterations for every one;
// --manhattan adds the Manhattan rotation stage last, as camloc-cli localize --manhattan;
// --translation-model adds the translation stage after it, averaged over the mirror image
// unless --translation-mirror off.)
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "core/base/openmp_wait.h"
#include "core/base/parallel.h"
#include "core/base/timer.h"
#include "core/geometry/perturb.h"
#include "core/localize/chained_localizer.h"
#include "core/localize/learned_localizer.h"
#include "core/localize/manhattan.h"
#include "core/localize/synthetic_room.h"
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
  std::vector<std::string> refine_paths;
  int refine_iterations = 1;
  bool manhattan = false;
  std::string translation_path, translation_mirror = "on";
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
    else if (a == "--candidates") options.num_candidates = std::atoi(next());
    else if (a == "--iterations") options.max_iterations = std::atoi(next());
    else if (a == "--threads") threads = std::atoi(next());
    else if (a == "--refine-model") refine_paths.push_back(next());
    else if (a == "--refine-iterations") refine_iterations = std::atoi(next());
    else if (a == "--manhattan") manhattan = true;
    else if (a == "--translation-model") translation_path = next();
    else if (a == "--translation-mirror") translation_mirror = next();
    else {
      std::fprintf(stderr, "usage: camloc-bench-localize [--frames N] [--model MODEL] [--candidates K] "
                           "[--iterations I] [--threads T] [--refine-model MODEL2 [--refine-iterations N]] "
                           "[--manhattan] [--translation-model MODEL3 [--translation-mirror on|off]]\n");
      return 2;
    }
  }
  if (translation_mirror != "on" && translation_mirror != "off") {
    std::fprintf(stderr, "error: --translation-mirror: expected on or off, got '%s'\n", translation_mirror.c_str());
    return 2;
  }
  if (frames < 1) frames = 1;
  const Status st = options.Check();
  if (!st.ok()) {
    std::fprintf(stderr, "error: %s\n", st.message().c_str());
    return 2;
  }
  model::SetComputeThreads(threads);
  options.threads = threads;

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
  localize::LearnedLocalizerOptions first_options = options;
  // A later learned stage evaluates the final pose anyway.
  first_options.score_final = refine_paths.empty() && translation_path.empty();
  std::vector<std::shared_ptr<const localize::Localizer>> stages{
      std::make_shared<const localize::LearnedLocalizer>(renderer, predictor, first_options)};
  for (size_t i = 0; i < refine_paths.size(); ++i) {  // as camloc-cli localize builds a cascade
    auto refine_net = model::PoseNet::Load(refine_paths[i]);
    if (!refine_net.ok()) {
      std::fprintf(stderr, "error: --refine-model: %s\n", refine_net.message().c_str());
      return 1;
    }
    const localize::LearnedLocalizerOptions refine_options =
        options.RefineStage(refine_iterations, 1, static_cast<int>(i),
                            /*last=*/i + 1 == refine_paths.size() && translation_path.empty());
    if (const Status rs = refine_options.Check(); !rs.ok()) {
      std::fprintf(stderr, "error: --refine-iterations: %s\n", rs.message().c_str());
      return 2;
    }
    stages.push_back(std::make_shared<const localize::LearnedLocalizer>(
        renderer,
        std::make_shared<localize::PoseNetPredictor>(std::make_shared<const model::PoseNet>(std::move(*refine_net))),
        refine_options));
  }
  if (manhattan) stages.push_back(std::make_shared<const localize::ManhattanLocalizer>());
  if (!translation_path.empty()) {  // as camloc-cli localize --translation-model
    auto net3 = model::PoseNet::Load(translation_path);
    if (!net3.ok()) {
      std::fprintf(stderr, "error: --translation-model: %s\n", net3.message().c_str());
      return 1;
    }
    stages.push_back(std::make_shared<const localize::LearnedLocalizer>(
        renderer,
        localize::MakeTranslationPredictor(std::make_shared<const model::PoseNet>(std::move(*net3)),
                                           /*mirror=*/translation_mirror == "on"),
        options.TranslationStage(static_cast<int>(refine_paths.size()))));
  }
  std::shared_ptr<const localize::Localizer> localizer =
      stages.size() == 1 ? stages[0] : std::make_shared<const localize::ChainedLocalizer>(std::move(stages));
  const PinholeCamera camera = localize::RoomCameraIntrinsics();

  PoseSampler sampler(7);
  std::vector<double> ms, render_ms, predict_ms, iterations;
  int failures = 0;
  const int warmup = 3;
  for (int f = 0; f < frames + warmup; ++f) {
    const Pose gt = localize::RoomCamera({sampler.Uniform(2.5, 5.5), sampler.Uniform(2, 4), sampler.Uniform(1.2, 1.8)},
                                         sampler.Uniform(-3.14159, 3.14159));
    auto image = localize::RenderRoomImage(*renderer, camera, gt);
    if (!image.ok()) {
      std::fprintf(stderr, "error: %s\n", image.message().c_str());
      return 1;
    }
    localize::Frame frame{*image, camera, f, 0.0};
    const Pose initial = sampler.Perturb(gt, PerturbationRange::Paper());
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
  std::printf("model %s (%s, %dx%d, %lld parameters)\n", model_path.empty() ? "random-init" : model_path.c_str(),
              predictor->name().c_str(), predictor->input_width(), predictor->input_height(),
              static_cast<long long>(predictor->net().parameter_count()));
  std::printf("map synthetic room, %zu points; image %dx%d\n", room.size(), camera.width, camera.height);
  std::printf("settings K=%d iterations=%d spread=%.2fm/%.1fdeg shrink=%.2f threads=%d (hardware %d)\n",
              options.num_candidates, options.max_iterations, options.spread_trans_m, options.spread_rot_deg,
              options.spread_shrink, threads, HardwareThreads());
  for (const std::string& path : refine_paths)
    std::printf("refine stage %s: %d iterations, plain regression\n", path.c_str(), refine_iterations);
  if (manhattan) std::printf("manhattan stage: rotation from the image's line segments\n");
  if (!translation_path.empty())
    std::printf("translation stage %s: 1 iteration, translation only, mirror averaging %s\n", translation_path.c_str(),
                translation_mirror.c_str());
  std::printf("frames %zu (after %d warm-up), failures %d\n", ms.size(), warmup, failures);
  std::printf("per frame (median): %.1f iterations, rendering %.2f ms, network %.2f ms\n", Quantile(iterations, 0.5),
              Quantile(render_ms, 0.5), Quantile(predict_ms, 0.5));
  std::printf("summary median_ms=%.2f p95_ms=%.2f\n", Quantile(ms, 0.5), Quantile(ms, 0.95));
  return 0;
}
