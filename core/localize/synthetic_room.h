// A small textured box room for tests and benchmarks of the localizers: a point cloud with
// intensity on the floor, ceiling and four walls, and camera images made by rendering its
// intensity (so that NMI has signal and the learned localizer has a map to render).
//
// World frame: origin at a floor corner, x along the width, y along the depth, z up; metres.
// Intensity in [0, 1], piecewise constant on square patches (patch_m) of pseudo-random grey
// levels, with a dark 5 cm border line every fourth patch so that edges have direction.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>

#include "core/base/status.h"
#include "core/geometry/camera.h"
#include "core/geometry/point_cloud.h"
#include "core/geometry/pose.h"
#include "core/render/depth_renderer.h"

namespace camloc::localize {

struct SyntheticRoomOptions {
  double width_m = 8.0;    // along x
  double depth_m = 6.0;    // along y
  double height_m = 3.0;   // along z
  double spacing_m = 0.05; // grid spacing of the points on every face
  double patch_m = 0.4;    // texture patch size
  uint64_t seed = 1;       // grey levels of the patches
};

PointCloud MakeSyntheticRoom(const SyntheticRoomOptions& options = {});

// A camera inside the room at `position` (world, m) looking horizontally along the world
// direction of heading `yaw_rad` (0 = +x), x right, y down: world_from_camera.
Pose RoomCamera(const Eigen::Vector3d& position, double yaw_rad);

// A 320 x 240 pinhole camera, fx = fy = 200 px (about 77 deg across).
PinholeCamera RoomCameraIntrinsics();

// The "photo" of the room from world_from_camera: map intensity rendered with 2-px splats
// and nearest-pixel inpainting, as 8-bit BGR (grey in all three channels). Pixels with no
// return are black.
Result<cv::Mat> RenderRoomImage(const render::DepthRenderer& renderer, const PinholeCamera& camera,
                                const Pose& world_from_camera);

}  // namespace camloc::localize
