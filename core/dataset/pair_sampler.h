// Training pairs made on the fly (EnforceNet, Chen & Wang, Sec. III): for a keyframe (the
// colour image taken at its ground-truth pose P_i), a guess P_d = P_i * delta is drawn
// uniformly per axis within the perturbation range (or, for a share of the pairs, along the
// parallax-only direction: ambiguous_share), the sparse map is rendered at P_d at
// network resolution, and the label is dP = P_d^-1 * P_i = delta^-1 in the depth camera's
// frame (translation metres, rotation vector radians). Any number of pairs can be made.
//
// Pair i of the stream is a pure function of (seed, i): its keyframe, its perturbation and
// its photometric augmentation are drawn from generators seeded with (seed, i). So the
// stream can seek (exact resume of training) and the same seed gives the same pairs with
// any number of worker threads. Worker threads render ahead of the trainer.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "core/base/status.h"
#include "core/geometry/camera.h"
#include "core/geometry/perturb.h"
#include "core/geometry/pose.h"
#include "core/model/pair_source.h"
#include "core/render/depth_renderer.h"

namespace camloc::dataset {

struct Keyframe {
  std::string image_path;   // colour image at the ground-truth pose
  Pose world_from_camera;   // P_i
  PinholeCamera camera;     // of the image (full resolution)
  int map_index = 0;        // which renderer (garage map) it belongs to
};

struct PhotometricAugmentation {
  bool enabled = true;
  double brightness = 20;     // additive, uniform in +-brightness (8-bit levels)
  double contrast = 0.2;      // multiplicative about the mean, uniform in 1 +- contrast
  double gamma = 0.25;        // exponent uniform in [1 / (1 + gamma), 1 + gamma]
  double noise_sigma = 4.0;   // Gaussian noise, sigma uniform in [0, noise_sigma]
};

struct PairSamplerOptions {
  PerturbationRange range = PerturbationRange::Paper();
  int width = 160, height = 120;   // network input: both images are made at this size
  int pairs_per_keyframe = 50;     // the length of an "epoch" is keyframes x this
  uint64_t seed = 1;
  int workers = 2;                 // rendering threads (0: none, render on Next)
  int prefetch = 64;               // pairs rendered ahead
  render::RenderOptions render;    // near/far, occlusion filter, intensity (for models
                                   // with the intensity plane), ...
  PhotometricAugmentation augmentation;
  // Diagnostic, never for a model meant to localize: the colour input is the map's depth
  // rendered at the true pose P_i (TrueDepthAsColour) instead of the camera image, so the
  // network sees two views of one modality. What it learns then bounds what the network
  // and the map's geometry allow, apart from matching colour to depth.
  bool colour_from_true_depth = false;
  // Share of the pairs (0-1) whose guess lies along the direction a localizer's errors are
  // left in: the range's sideways (x) and vertical (y) shift, each paired with the turn about
  // the other image axis that keeps the scene at one depth d in place (d uniform in
  // [ambiguous_depth_min_m, ambiguous_depth_max_m]: AmbiguousDelta), plus a fifth of the
  // range's rotation as independent noise; forward shift as the range draws it. Such a
  // guess and the truth differ only by parallax (nearer things moving against farther
  // ones), which is the cue these pairs make a network learn.
  double ambiguous_share = 0;
  double ambiguous_depth_min_m = 3, ambiguous_depth_max_m = 15;
  Status Check() const;
  PairSamplerOptions() {
    render.occlusion_filter = true;
    render.occlusion_window_px = 5;
    render.threads = 1;  // parallelism comes from the workers
  }
};

// A depth image (CV_32FC1, metres, 0 = no return) as an 8-bit BGR image: grey
// min(255, round(510 / z)) (2 m and nearer white, 10 m 51, 30 m 17), black where there is
// no return.
cv::Mat TrueDepthAsColour(const cv::Mat& depth);

// The camera_true_from_camera_guess delta of a guess shifted by (sx, sy, sz) metres in its
// camera frame (x right, y down, z forward) and turned so that the point at depth d on the
// true camera's optical axis stays on the guess camera's optical axis: pitch (about y)
// -atan(sx / (d - sz)), roll (about x) atan(sy / (d - sz)) (d - sz at least d / 10);
// `extra` (roll, pitch, yaw, radians) is added.
Pose AmbiguousDelta(const Eigen::Vector3d& shift_m, double depth_m,
                    const Eigen::Vector3d& extra_rpy_rad = Eigen::Vector3d::Zero());

class PairSampler : public model::PairSource {
 public:
  // `maps[k.map_index]` renders the map of keyframe k. Fails on the first Next when a
  // keyframe's image is unreadable or of another size than its camera.
  PairSampler(std::vector<Keyframe> keyframes,
              std::vector<std::shared_ptr<const render::DepthRenderer>> maps,
              PairSamplerOptions options, std::string description = {});
  ~PairSampler() override;

  Status Next(int batch, std::vector<model::TrainingPair>* pairs) override;
  Status Seek(int64_t index) override;
  // Keyframes x pairs_per_keyframe (one epoch).
  int64_t Size() const override;
  std::string Description() const override { return description_; }

  // Pair `index` of the stream, made on the calling thread (what the workers run).
  Result<model::TrainingPair> MakePair(int64_t index) const;
  // The guess P_d of pair `index` and its keyframe (for tests and tools).
  Pose Guess(int64_t index, int* keyframe) const;

 private:
  Result<cv::Mat> SmallImage(int keyframe) const;
  void StartWorkers();
  void StopWorkers();
  void WorkerLoop();

  std::vector<Keyframe> keyframes_;
  std::vector<std::shared_ptr<const render::DepthRenderer>> maps_;
  PairSamplerOptions options_;
  std::string description_;

  mutable std::mutex image_mu_;
  mutable std::map<int, cv::Mat> images_;  // resized keyframe images

  std::mutex mu_;
  std::condition_variable cv_;
  std::map<int64_t, Result<model::TrainingPair>> ready_;
  int64_t next_consume_ = 0;   // index the trainer takes next
  int64_t next_produce_ = 0;   // index a worker takes next
  bool stop_ = false;
  std::vector<std::thread> workers_;
};

}  // namespace camloc::dataset
