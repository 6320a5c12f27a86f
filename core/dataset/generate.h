// Generates a synthetic data set with the simulator (core/sim) in the layout of layout.h:
// per garage a LiDAR survey map, then per collection time, trajectory and camera mounting
// a sequence of ray-traced images with ground-truth poses. The same options and seed give
// the same bytes. Each sequence is written into a temporary folder and renamed when
// complete (meta.json last), so an interrupted or failed run never leaves a half-written
// sequence that looks complete; a rerun skips the sequences already complete.
#pragma once

#include <cstdint>
#include <string>

#include "core/base/progress.h"
#include "core/base/status.h"
#include "core/geometry/pose.h"
#include "core/sim/camera_render.h"
#include "core/sim/lidar.h"
#include "core/sim/paths.h"
#include "core/sim/world.h"

namespace camloc::dataset {

struct GenerateOptions {
  std::string out_dir;
  uint64_t seed = 1;
  int garages = 1;
  int times = 2;         // collection times; T0 is the survey time
  int trajectories = 2;
  int mountings = 2;     // 0 forward, 1 side-left, 2 rear, 3 side-right
  int frames = 100;      // keyframes per sequence
  int width = 640, height = 480;
  double fx = 500, fy = 500;  // pixels; the principal point is the image centre
  int threads = 0;            // 0 = all hardware threads
  bool overwrite = false;     // replace complete sequences made with other options
  sim::GarageOptions garage = sim::GarageOptions::Demo();
  sim::SurveyOptions survey;
  sim::TrajectoryOptions trajectory;
  sim::CameraRenderOptions render;

  // "demo": 1 garage, 2 times, 2 trajectories, 2 mountings, 100 frames (800 images).
  // "paper": 2 full-size garages, 3 times, 3 trajectories, 2 mountings, 60 frames
  // (2,160 images; 1,080 keyframe positions of the vehicle).
  // "tiny": a small garage and small images, for tests.
  static Result<GenerateOptions> Preset(const std::string& name);
  Status Check() const;
};

struct GenerateReport {
  int sequences_written = 0, sequences_skipped = 0;
  int garages_surveyed = 0;
  int64_t images = 0;
  int64_t camera_rays = 0, lidar_rays = 0;
  double survey_seconds = 0, render_seconds = 0, total_seconds = 0;
};

// The seed of garage g of a data set made with `seed`.
uint64_t GarageSeed(uint64_t seed, int garage);

// vehicle_from_camera of mounting k (OpenCV camera frame; vehicle x forward, y left, z up).
Pose VehicleFromCamera(int mounting);

Result<GenerateReport> GenerateDataset(const GenerateOptions& options, Progress* progress = nullptr);

}  // namespace camloc::dataset
