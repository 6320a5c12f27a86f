// `camloc-cli generate`: makes a synthetic data set (garage maps + posed camera sequences).
#include <csignal>
#include <cstdio>
#include <memory>
#include <optional>

#include "core/base/progress.h"
#include "core/dataset/generate.h"
#include "tools/command.h"

namespace camloc::cli {
namespace {

CancelFlag g_cancel;
extern "C" void OnSigint(int) { g_cancel.Cancel(); }

struct Args {
  std::string preset = "demo", out;
  std::optional<uint64_t> seed;
  std::optional<int> garages, times, trajectories, mountings, frames, width, height, threads;
  std::optional<double> fx, fy;
  bool overwrite = false, quiet = false;
};

CommandRegistrar registrar("generate", 10, [](CLI::App& app) {
  app.description(
      "Generate a synthetic data set: procedural garages, a VLP-16-like LiDAR survey map per garage, and "
      "ray-traced camera sequences with ground-truth poses (layout in the README, section 'Synthetic garages'). The same seed "
      "gives the same bytes; a rerun skips sequences already complete; Ctrl-C leaves no half-written sequence.");
  auto a = std::make_shared<Args>();
  app.add_option("--preset", a->preset, "demo (1 garage, 2 times, 2 trajectories, 2 mountings, 100 frames), "
                                        "paper (2 garages, 3 times, 3 trajectories, 2 mountings, 60 frames) or tiny")
      ->capture_default_str();
  app.add_option("--out,-o", a->out, "output folder")->required();
  app.add_option("--seed", a->seed, "random seed (default 1)");
  app.add_option("--garages", a->garages, "number of garages (overrides the preset)");
  app.add_option("--times", a->times, "collection times per garage, T0 = survey time");
  app.add_option("--trajectories", a->trajectories, "trajectories per collection time");
  app.add_option("--mountings", a->mountings, "camera mountings (0 forward, 1 side-left, 2 rear, 3 side-right)");
  app.add_option("--frames", a->frames, "keyframes per sequence");
  app.add_option("--width", a->width, "image width (pixels)");
  app.add_option("--height", a->height, "image height (pixels)");
  app.add_option("--fx", a->fx, "focal length x (pixels)");
  app.add_option("--fy", a->fy, "focal length y (pixels)");
  app.add_option("--threads", a->threads, "worker threads (0 = all)");
  app.add_flag("--overwrite", a->overwrite, "replace sequences made with other options");
  app.add_flag("--quiet,-q", a->quiet, "no progress line");
  return [a]() {
    auto preset = dataset::GenerateOptions::Preset(a->preset);
    if (!preset.ok()) {
      std::fprintf(stderr, "error: %s\n", preset.message().c_str());
      return static_cast<int>(kExitUsage);
    }
    dataset::GenerateOptions o = *preset;
    o.out_dir = a->out;
    if (a->seed) o.seed = *a->seed;
    if (a->garages) o.garages = *a->garages;
    if (a->times) o.times = *a->times;
    if (a->trajectories) o.trajectories = *a->trajectories;
    if (a->mountings) o.mountings = *a->mountings;
    if (a->frames) o.frames = *a->frames;
    if (a->width || a->height) {
      // Keep the field of view unless the focal lengths are given too.
      const int w = a->width.value_or(o.width), h = a->height.value_or(o.height);
      o.fx *= static_cast<double>(w) / o.width;
      o.fy *= static_cast<double>(h) / o.height;
      o.width = w;
      o.height = h;
    }
    if (a->fx) o.fx = *a->fx;
    if (a->fy) o.fy = *a->fy;
    if (a->threads) o.threads = *a->threads;
    o.overwrite = a->overwrite;
    if (Status s = o.Check(); !s.ok()) {
      std::fprintf(stderr, "error: %s\n", s.message().c_str());
      return static_cast<int>(kExitUsage);
    }
    auto previous = std::signal(SIGINT, OnSigint);
    ConsoleProgress progress(&g_cancel, 0.5, !a->quiet);
    auto report = dataset::GenerateDataset(o, &progress);
    progress.Finish();
    std::signal(SIGINT, previous);
    if (!report.ok()) {
      if (g_cancel.IsCancelled()) {
        std::fprintf(stderr, "interrupted: complete sequences are kept in %s; rerun to finish\n", o.out_dir.c_str());
        return static_cast<int>(kExitInterrupted);
      }
      return Fail(report.message());
    }
    const auto& r = *report;
    std::printf("wrote %d sequences (%lld images), skipped %d complete, surveyed %d garages into %s\n",
                r.sequences_written, static_cast<long long>(r.images), r.sequences_skipped, r.garages_surveyed,
                o.out_dir.c_str());
    std::printf("time: %.1f s total (survey %.1f s, %.2f Mrays/s; images %.1f s, %.2f Mrays/s)\n", r.total_seconds,
                r.survey_seconds, r.survey_seconds > 0 ? r.lidar_rays / r.survey_seconds / 1e6 : 0.0,
                r.render_seconds, r.render_seconds > 0 ? r.camera_rays / r.render_seconds / 1e6 : 0.0);
    return static_cast<int>(kExitOk);
  };
});

}  // namespace
}  // namespace camloc::cli
