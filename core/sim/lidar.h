// LiDAR simulation: a Velodyne VLP-16-like spinning sensor and the survey that builds the
// sparse map (scans accumulated in the world frame, voxel-downsampled).
#pragma once

#include <cstdint>
#include <memory>

#include "core/base/progress.h"
#include "core/base/status.h"
#include "core/geometry/point_cloud.h"
#include "core/geometry/pose.h"
#include "core/geometry/trajectory.h"
#include "core/sim/ray_scene.h"
#include "core/sim/world.h"

namespace camloc::sim {

struct LidarOptions {
  int beams = 16;
  double min_elevation_deg = -15, max_elevation_deg = 15;  // beams evenly spaced (2 deg)
  double azimuth_step_deg = 0.2;                           // 1800 firings a revolution
  double rate_hz = 10;                                     // revolutions per second
  double min_range_m = 0.5, max_range_m = 100;
  double range_noise_m = 0.03;                             // 1 sigma
  double dropout = 0.01;                                   // probability a return is lost
  double mount_height_m = 1.8;                             // above the floor, vehicle frame
  Status Check() const;
  int firings() const;  // azimuth steps per revolution
};

struct SurveyOptions {
  LidarOptions lidar;
  double speed_mps = 5.0;       // vehicle speed while surveying
  double scan_spacing_m = 1.0;  // distance between accumulated scans (SLAM keyframes)
  double pose_noise_m = 0.01;   // per-scan pose error of the accumulated map (1 sigma)
  double pose_noise_deg = 0.05;
  double voxel_m = 0.1;         // voxel grid of the map (centroid per voxel)
  int threads = 0;              // 0 = all hardware threads
  uint64_t seed = 1;
  Status Check() const;
};

struct SurveyResult {
  PointCloud map;              // world frame, intensity 0-255
  Trajectory world_from_lidar; // ground-truth pose at the start of each scan
  int64_t rays = 0;            // rays cast
  int64_t returns = 0;         // points before the voxel filter
};

// One revolution. The sensor moves during the sweep: firing a uses lidar pose
// world_from_lidar_at(a). Points are returned in the world frame (ground truth geometry).
// Intensity (0-255) = 255 * reflectivity * cos(incidence) plus noise.
struct ScanPoint {
  Eigen::Vector3f world;   // metres
  float intensity;
  float range_m;
};
void SimulateScan(const World& world, const RayScene& scene, const LidarOptions& options,
                  const Pose& world_from_lidar_start, const Pose& world_from_lidar_end, uint64_t seed,
                  std::vector<ScanPoint>* points);

// Drives the survey route through every aisle of the time-0 world and builds the map.
Result<SurveyResult> RunSurvey(const World& world, const RayScene& scene, const SurveyOptions& options,
                               Progress* progress = nullptr);

// Centroid voxel filter (xyz and intensity averaged), output ordered by voxel index.
PointCloud VoxelCentroids(const PointCloud& cloud, double voxel_m);

// vehicle_from_lidar: the sensor sits mount_height_m above the vehicle origin, axes aligned.
Pose VehicleFromLidar(const LidarOptions& options);

}  // namespace camloc::sim
