// RGB camera simulation: one primary ray a pixel (16-ray packets), direct light from the
// nearest lit fixtures with shadow rays, ambient light, daylight through the openings,
// exposure and gain, vignetting, read and shot noise, gamma. Deterministic: the noise of a
// pixel is a function of (frame seed, pixel), never of thread scheduling.
#pragma once

#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "core/base/status.h"
#include "core/geometry/camera.h"
#include "core/geometry/pose.h"
#include "core/sim/ray_scene.h"
#include "core/sim/world.h"

namespace camloc::sim {

struct CameraRenderOptions {
  int threads = 0;             // 0 = all hardware threads
  int shadow_lights = 2;       // nearest lights tested with a shadow ray (0 = no shadows)
  double light_range_m = 14;   // fixtures farther than this do not light a point
  double light_scale = 4.0;    // radiance of a fixture (relative units)
  double vignetting = 0.35;    // relative fall-off at the image corners
  bool noise = true;
  Status Check() const;
};

struct RenderStats {
  int64_t primary_rays = 0;
  int64_t shadow_rays = 0;
};

class CameraRenderer {
 public:
  // `scene` must have been built from world.mesh.
  CameraRenderer(const World& world, std::shared_ptr<const RayScene> scene, const CameraRenderOptions& options);

  // 8-bit BGR image (CV_8UC3) seen from world_from_camera (OpenCV camera frame). `depth`
  // (optional) receives CV_32FC1 z-depth in metres, 0 = nothing hit.
  cv::Mat Render(const PinholeCamera& camera, const Pose& world_from_camera, uint64_t frame_seed,
                 cv::Mat* depth = nullptr, RenderStats* stats = nullptr) const;

 private:
  struct Candidates {
    std::vector<int> lights;  // on lights near a grid cell, nearest first
  };
  const World& world_;
  std::shared_ptr<const RayScene> scene_;
  CameraRenderOptions options_;
  Eigen::Vector3f light_color_;
  double cell_m_ = 2.0;
  int grid_w_ = 0, grid_h_ = 0;
  std::vector<Candidates> grid_;
};

}  // namespace camloc::sim
