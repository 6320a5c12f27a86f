#include "core/map/frustum.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace camloc::map {

namespace {
void NormalisedBounds(const PinholeCamera& cam, double margin_px, double* x0, double* x1,
                      double* y0, double* y1) {
  const double u0 = -0.5 - margin_px, u1 = cam.width - 0.5 + margin_px;
  const double v0 = -0.5 - margin_px, v1 = cam.height - 0.5 + margin_px;
  if (cam.distortion.IsZero()) {
    *x0 = (u0 - cam.cx) / cam.fx;
    *x1 = (u1 - cam.cx) / cam.fx;
    *y0 = (v0 - cam.cy) / cam.fy;
    *y1 = (v1 - cam.cy) / cam.fy;
    return;
  }
  // Undistort a dense sampling of the border and keep the extremes.
  *x0 = *y0 = std::numeric_limits<double>::max();
  *x1 = *y1 = std::numeric_limits<double>::lowest();
  const int n = 64;
  for (int i = 0; i <= n; ++i) {
    const double s = static_cast<double>(i) / n;
    const Eigen::Vector2d border[4] = {{u0 + s * (u1 - u0), v0},
                                       {u0 + s * (u1 - u0), v1},
                                       {u0, v0 + s * (v1 - v0)},
                                       {u1, v0 + s * (v1 - v0)}};
    for (const auto& uv : border) {
      const Eigen::Vector3d p = cam.Unproject(uv, 1.0);
      *x0 = std::min(*x0, p.x());
      *x1 = std::max(*x1, p.x());
      *y0 = std::min(*y0, p.y());
      *y1 = std::max(*y1, p.y());
    }
  }
  const double wx = 0.02 * (*x1 - *x0), wy = 0.02 * (*y1 - *y0);
  *x0 -= wx;
  *x1 += wx;
  *y0 -= wy;
  *y1 += wy;
}
}  // namespace

Eigen::Vector4d NormalisedImageBounds(const PinholeCamera& camera, double margin_px) {
  Eigen::Vector4d b;
  NormalisedBounds(camera, margin_px, &b[0], &b[1], &b[2], &b[3]);
  return b;
}

Frustum Frustum::FromCamera(const PinholeCamera& camera, const Pose& camera_from_map,
                            double near_m, double far_m, double margin_px) {
  double x0, x1, y0, y1;
  NormalisedBounds(camera, margin_px, &x0, &x1, &y0, &y1);
  const double slack = std::isfinite(far_m) ? 1e-4 * far_m + 1e-6 : 1e-6;
  // Planes in the camera frame, (n, d) with n . p + d >= 0 inside.
  std::array<Eigen::Vector4d, 6> cam_planes = {
      Eigen::Vector4d(1, 0, -x0, 0),   // x >= x0 z
      Eigen::Vector4d(-1, 0, x1, 0),   // x <= x1 z
      Eigen::Vector4d(0, 1, -y0, 0),   // y >= y0 z
      Eigen::Vector4d(0, -1, y1, 0),   // y <= y1 z
      Eigen::Vector4d(0, 0, 1, -(near_m - slack)),
      std::isfinite(far_m) ? Eigen::Vector4d(0, 0, -1, far_m + slack)
                           : Eigen::Vector4d(0, 0, 0, 1)};  // always satisfied
  const Eigen::Matrix3d R = camera_from_map.RotationMatrix();
  const Eigen::Vector3d t = camera_from_map.translation();
  Frustum f;
  for (int i = 0; i < 6; ++i) {
    const Eigen::Vector3d n_cam = cam_planes[i].head<3>();
    const double norm = n_cam.norm();
    // n_cam . (R p + t) + d = (R^T n_cam) . p + (n_cam . t + d)
    Eigen::Vector3d n_map = R.transpose() * n_cam;
    double d = n_cam.dot(t) + cam_planes[i][3];
    if (norm > 0) {
      n_map /= norm;
      d /= norm;
    }
    f.planes[i] << n_map, d;
  }
  return f;
}

bool Frustum::Contains(const Eigen::Vector3d& p) const {
  for (const auto& pl : planes)
    if (pl.head<3>().dot(p) + pl[3] < 0) return false;
  return true;
}

Overlap Frustum::Test(const Aabb& box) const {
  if (box.empty()) return Overlap::kOutside;
  const Eigen::Vector3d lo = box.min.cast<double>(), hi = box.max.cast<double>();
  bool inside = true;
  for (const auto& pl : planes) {
    // The corner farthest along n (p-vertex) and the one farthest against it (n-vertex).
    Eigen::Vector3d pv, nv;
    for (int k = 0; k < 3; ++k) {
      pv[k] = pl[k] >= 0 ? hi[k] : lo[k];
      nv[k] = pl[k] >= 0 ? lo[k] : hi[k];
    }
    if (pl.head<3>().dot(pv) + pl[3] < 0) return Overlap::kOutside;
    if (pl.head<3>().dot(nv) + pl[3] < 0) inside = false;
  }
  return inside ? Overlap::kInside : Overlap::kPartial;
}

}  // namespace camloc::map
