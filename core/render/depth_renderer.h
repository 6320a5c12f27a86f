// Depth images of the sparse map seen by a pinhole camera: the projection used by the
// localizer, the training-pair generator and every image pane.
//
// Conventions:
//  * the map is in the world frame; the pose given to Render is camera_from_world
//    (p_cam = camera_from_world * p_world), camera frame as in core/geometry/camera.h
//    (x right, y down, z forward, metres);
//  * depth is z in the camera frame (metres along the optical axis, not the range),
//    float32, 0 = no return;
//  * a point lands on the pixel nearest to its projection: pixel (round(u), round(v)),
//    pixel centres at integer coordinates, so (0, 0) is the centre of the top-left pixel;
//  * z-buffer: the nearest point wins each pixel; equal depths go to the point stored
//    first in the map index (deterministic, whatever the thread count);
//  * a splat of radius r >= 1 px fills the disk (or square) of pixels within r of the
//    point's pixel with its depth where it is nearer. Points whose pixel lies outside the
//    image but within r of it contribute the part of their splat that is inside;
//  * intensity (optional) is the map intensity of the point that won the pixel.
//
// Occlusion filter (points of a far surface seen through the gaps of a near one): a
// cone test in image space after Pintus et al. ("Real-time rendering of massive
// unstructured raw point clouds using screen-space operators", VAST 2011), as used by
// CMRNet. On the one-pixel z-buffer, for each drawn pixel p (3-D point X_p back-projected
// from the pixel centre and its depth), the neighbours q within the window of
// occlusion_window_px x occlusion_window_px pixels that are nearer (z_q < z_p) and lie
// within occlusion_cone_deg of the line of sight from X_p to the camera (the angle
// between X_q - X_p and -X_p) are occluders. The window is split into four quadrants
// around p; p is hidden when every quadrant holds an occluder, i.e. when nearer points
// close the view cone from all sides. A point at the silhouette of a near object keeps
// an open side and stays; a receding floor has nearer neighbours only below and stays.
// The window must be wider than twice the pixel spacing of the nearest surface to close
// its gaps. Hidden points are removed before splatting.
//
// Inpainting fills empty pixels within inpaint_radius_px of a drawn pixel (others stay
// 0): kNearest copies the nearest drawn pixel (Euclidean, 5x5 mask distance transform);
// kNavierStokes uses OpenCV's cv::inpaint(..., cv::INPAINT_NS) (Bertalmio, Bertozzi and
// Sapiro, CVPR 2001) with the same radius. The intensity image is filled the same way.
//
// Thread safety: Render is const and keeps its scratch buffers per calling thread, so one
// DepthRenderer may be used by many threads at once.
#pragma once

#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <string>

#include "core/base/status.h"
#include "core/geometry/camera.h"
#include "core/geometry/point_cloud.h"
#include "core/geometry/pose.h"
#include "core/map/tiled_map.h"

namespace camloc::render {

enum class Inpaint { kNone, kNearest, kNavierStokes };
enum class SplatShape { kDisk, kSquare };
// How worker threads share the z-buffer: one buffer updated by atomic compare-and-swap
// minimum on packed (depth, index) keys, or one buffer per thread merged afterwards.
enum class ZBufferMerge { kAtomicMin, kPerThread };

std::string ToString(Inpaint m);                  // "none", "nearest", "ns"
Result<Inpaint> ParseInpaint(const std::string& name);

struct RenderOptions {
  double near_m = 0.1;    // points with z < near_m are not drawn (metres, > 0)
  double far_m = 200.0;   // points with z > far_m are not drawn (metres; may be +inf)

  int splat_radius_px = 0;  // 0 = one pixel per point
  SplatShape splat_shape = SplatShape::kDisk;

  bool intensity = false;  // also produce the intensity image (when the map has intensity)

  bool occlusion_filter = false;
  int occlusion_window_px = 9;       // odd, 3..31: the neighbourhood examined
  double occlusion_cone_deg = 5.0;   // half-angle of the view cone, (0, 90)

  Inpaint inpaint = Inpaint::kNone;
  int inpaint_radius_px = 3;  // 1..64

  int threads = 0;  // 0 = automatic: one worker per 400 k points to test, at most all cores
  ZBufferMerge zbuffer_merge = ZBufferMerge::kAtomicMin;
  bool cull = true;  // false: test every map point, ignoring the tile index (reference)

  Status Check() const;
};

struct RenderResult {
  cv::Mat depth;              // CV_32FC1, height x width, metres, 0 = no return
  cv::Mat intensity;          // CV_32FC1 map intensity, 0 where none; empty unless
                              // options.intensity and the map has intensity
  int64_t points_drawn = 0;       // points that own at least one pixel of `depth`
  int64_t points_in_frustum = 0;  // points inside near/far and the (splat-widened) image
  int64_t points_tested = 0;      // points of the tiles that passed culling
  int64_t tiles_tested = 0;       // tiles that passed culling
};

class DepthRenderer {
 public:
  // Builds the tile index of the map (world frame) once; the renderer keeps the index,
  // not `map_world`. A map that cannot be indexed makes every Render fail with the reason.
  explicit DepthRenderer(std::shared_ptr<const PointCloud> map_world,
                         const map::MapIndexOptions& index_options = {});
  explicit DepthRenderer(const PointCloud& map_world,
                         const map::MapIndexOptions& index_options = {});
  // Shares an index built elsewhere (must not be null).
  explicit DepthRenderer(std::shared_ptr<const map::TiledMap> index);

  // Fails (with the reason) on an empty or unindexable map, a bad camera (non-finite or
  // non-positive intrinsics, zero image size), a non-finite pose or bad options.
  Result<RenderResult> Render(const PinholeCamera& camera, const Pose& camera_from_world,
                              const RenderOptions& options = {}) const;

  const map::TiledMap& index() const { return *index_; }
  std::shared_ptr<const map::TiledMap> shared_index() const { return index_; }
  const Status& index_status() const { return index_status_; }

 private:
  std::shared_ptr<const map::TiledMap> index_;
  Status index_status_;
};

// One-off projection of a cloud without building an index (every point is tested): for
// a single scan, e.g. a KITTI frame with camera_from_lidar. Same errors as Render.
Result<RenderResult> RenderPoints(const PointCloud& cloud, const PinholeCamera& camera,
                                  const Pose& camera_from_cloud, const RenderOptions& options = {});

}  // namespace camloc::render
