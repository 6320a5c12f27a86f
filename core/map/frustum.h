// The view frustum of a pinhole camera as half-spaces in the map (world) frame, for
// culling tiles of the map before projecting their points.
#pragma once

#include <Eigen/Core>
#include <array>
#include <limits>

#include "core/geometry/camera.h"
#include "core/geometry/pose.h"

namespace camloc::map {

// Axis-aligned box in the map frame (metres); empty when min > max.
struct Aabb {
  Eigen::Vector3f min{Eigen::Vector3f::Constant(std::numeric_limits<float>::max())};
  Eigen::Vector3f max{Eigen::Vector3f::Constant(std::numeric_limits<float>::lowest())};
  void Extend(const Eigen::Vector3f& p) { min = min.cwiseMin(p); max = max.cwiseMax(p); }
  void Extend(const Aabb& b) { min = min.cwiseMin(b.min); max = max.cwiseMax(b.max); }
  bool empty() const { return (min.array() > max.array()).any(); }
};

// Bounds [x0, x1] x [y0, y1] of the normalised image coordinates (x/z, y/z in the camera
// frame) of the image widened by margin_px pixels on every side. With lens distortion:
// the extremes of the undistorted border (sampled), widened by 2 % of their span.
Eigen::Vector4d NormalisedImageBounds(const PinholeCamera& camera, double margin_px);

enum class Overlap { kOutside, kPartial, kInside };

// Convex region {p : n_i . p + d_i >= 0 for all six planes}, planes stored as (n, d) with
// n a unit normal pointing inwards, in the map frame.
struct Frustum {
  std::array<Eigen::Vector4d, 6> planes;  // left, right, top, bottom, near, far

  // The region whose points project (without distortion) inside the image widened by
  // `margin_px` on every side, at depth z in [near_m - slack, far_m + slack] in the
  // camera frame (slack = 1e-4 * far_m, so the culling is conservative with respect
  // to a per-point test in float). `camera_from_map` maps map points into the camera
  // frame (OpenCV convention: x right, y down, z forward). far_m may be +infinity.
  // With lens distortion the side planes bound the undistorted directions of the image
  // border (sampled), widened by 2 %.
  static Frustum FromCamera(const PinholeCamera& camera, const Pose& camera_from_map,
                            double near_m, double far_m, double margin_px = 1.0);

  bool Contains(const Eigen::Vector3d& p_map) const;
  // Conservative: kOutside only when the box is certainly outside.
  Overlap Test(const Aabb& box) const;
};

}  // namespace camloc::map
