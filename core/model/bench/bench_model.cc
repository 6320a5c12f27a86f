// camloc-bench-model: forward latency of the pose network for 1 and 8 depth images, and
// training throughput, at the default input size (160 x 120).
//
//   camloc-bench-model [--threads N] [--channels C] [--train-steps S] [--reps R]
//                      [--trunk stacked|correlation] [--radius R]
//
// The last line is `summary infer1_ms=<x> infer8_ms=<y> train_samples_s=<z>` (medians of
// R forward calls; samples/s over S training steps of batch 16, validation excluded).
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <unistd.h>
#include <filesystem>
#include <string>
#include <vector>

#include "core/base/parallel.h"
#include "core/base/timer.h"
#include "core/model/pose_net.h"
#include "core/model/synthetic_pairs.h"
#include "core/model/trainer.h"

namespace {

using namespace camloc;
using namespace camloc::model;

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

int Usage() {
  std::fprintf(stderr,
               "usage: camloc-bench-model [--threads N] [--channels C] [--train-steps S] [--reps R]\n"
               "                          [--trunk stacked|correlation] [--radius R]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  int threads = HardwareThreads();
  int channels = ModelConfig{}.base_channels;
  int train_steps = 30;
  int reps = 30;
  ModelConfig config;  // 160 x 120, EnforceNet
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (i + 1 >= argc) return Usage();
    if (arg == "--trunk") {
      auto trunk = ParseTrunk(argv[++i]);
      if (!trunk.ok()) return Usage();
      config.trunk = *trunk;
      continue;
    }
    const int v = std::atoi(argv[++i]);
    if (arg == "--threads") threads = v;
    else if (arg == "--channels") channels = v;
    else if (arg == "--train-steps") train_steps = v;
    else if (arg == "--reps") reps = v;
    else if (arg == "--radius") config.correlation_radius = v;
    else return Usage();
    if (v <= 0) return Usage();
  }
  SetComputeThreads(threads);
  config.base_channels = channels;
  SyntheticPairOptions synth;
  synth.width = config.input_width;
  synth.height = config.input_height;
  const auto pairs = MakeSyntheticPairs(64, 1, synth);

  auto net = PoseNet::Create(config);
  if (!net.ok()) {
    std::fprintf(stderr, "error: %s\n", net.message().c_str());
    return 1;
  }
  std::printf("network: %s, %s trunk, %dx%d, base channels %d, %lld parameters, %d threads\n",
              ArchitectureName(config.arch).c_str(), TrunkName(config.trunk).c_str(), config.input_width,
              config.input_height, channels, static_cast<long long>(net->parameter_count()), threads);

  auto latency = [&](int n) {
    std::vector<cv::Mat> depths;
    for (int i = 0; i < n; ++i) depths.push_back(pairs[i].depth);
    for (int i = 0; i < 3; ++i) net->Predict(pairs[0].rgb, depths);  // warm-up
    std::vector<double> ms;
    for (int r = 0; r < reps; ++r) {
      Timer t;
      net->Predict(pairs[0].rgb, depths);
      ms.push_back(t.Millis());
    }
    return Median(ms);
  };
  const double infer1 = latency(1);
  const double infer8 = latency(8);
  std::printf("inference: 1 pair %.2f ms, 8 pairs %.2f ms (median of %d)\n", infer1, infer8, reps);

  const std::string dir =
      (std::filesystem::temp_directory_path() / ("camloc-bench-model-" + std::to_string(::getpid())))
          .string();
  TrainOptions options;
  options.model = config;
  options.batch_size = 16;
  options.epochs = 1;
  options.steps_per_epoch = train_steps;
  options.threads = threads;
  options.output_dir = dir;
  options.checkpoint_every_steps = 0;
  InMemoryPairSource source(pairs, "benchmark: synthetic rectangles");
  auto summary = Train(options, source, nullptr, nullptr);
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
  if (!summary.ok()) {
    std::fprintf(stderr, "error: %s\n", summary.message().c_str());
    return 1;
  }
  std::printf("training: %d steps of batch 16 in %.1f s, %.1f samples/s\n", train_steps,
              summary->train_seconds, summary->samples_per_s);
  std::printf("summary infer1_ms=%.3f infer8_ms=%.3f train_samples_s=%.1f\n", infer1, infer8,
              summary->samples_per_s);
  return 0;
}
