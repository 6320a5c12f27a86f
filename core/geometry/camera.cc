#include "core/geometry/camera.h"

#include <cmath>
#include <sstream>

namespace camloc {

Status PinholeCamera::Check() const {
  std::ostringstream e;
  if (!(std::isfinite(fx) && std::isfinite(fy) && std::isfinite(cx) && std::isfinite(cy)))
    e << "intrinsics must be finite (fx=" << fx << " fy=" << fy << " cx=" << cx << " cy=" << cy << ")";
  else if (!(fx > 0 && fy > 0))
    e << "focal lengths must be positive (fx=" << fx << ", fy=" << fy << ")";
  else if (width <= 0 || height <= 0)
    e << "image size must be positive (width=" << width << ", height=" << height << ")";
  else {
    const double d[5] = {distortion.k1, distortion.k2, distortion.p1, distortion.p2, distortion.k3};
    for (double v : d)
      if (!std::isfinite(v)) {
        e << "distortion coefficients must be finite";
        break;
      }
  }
  const std::string msg = e.str();
  return msg.empty() ? Status::Ok() : Status::Error("camera: " + msg);
}

Eigen::Matrix3d PinholeCamera::K() const {
  Eigen::Matrix3d k;
  k << fx, 0, cx, 0, fy, cy, 0, 0, 1;
  return k;
}

namespace {
Eigen::Vector2d Distort(const Distortion& d, const Eigen::Vector2d& xy) {
  const double x = xy.x(), y = xy.y();
  const double r2 = x * x + y * y;
  const double radial = 1 + r2 * (d.k1 + r2 * (d.k2 + r2 * d.k3));
  return {x * radial + 2 * d.p1 * x * y + d.p2 * (r2 + 2 * x * x),
          y * radial + d.p1 * (r2 + 2 * y * y) + 2 * d.p2 * x * y};
}
}  // namespace

Eigen::Vector2d PinholeCamera::Project(const Eigen::Vector3d& p) const {
  Eigen::Vector2d xy(p.x() / p.z(), p.y() / p.z());
  if (!distortion.IsZero()) xy = Distort(distortion, xy);
  return {fx * xy.x() + cx, fy * xy.y() + cy};
}

bool PinholeCamera::ProjectToImage(const Eigen::Vector3d& p_cam, Eigen::Vector2d* uv) const {
  if (!(p_cam.z() > 0)) return false;
  *uv = Project(p_cam);
  return InImage(*uv);
}

Eigen::Vector3d PinholeCamera::Unproject(const Eigen::Vector2d& uv, double depth) const {
  const Eigen::Vector2d target((uv.x() - cx) / fx, (uv.y() - cy) / fy);
  Eigen::Vector2d xy = target;
  if (!distortion.IsZero()) {
    // Fixed-point iteration x <- x - (distort(x) - target); converges for moderate distortion.
    for (int i = 0; i < 50; ++i) {
      const Eigen::Vector2d err = Distort(distortion, xy) - target;
      xy -= err;
      if (err.squaredNorm() < 1e-24) break;
    }
  }
  return {xy.x() * depth, xy.y() * depth, depth};
}

PinholeCamera PinholeCamera::Rescaled(int new_width, int new_height) const {
  const double sx = static_cast<double>(new_width) / width;
  const double sy = static_cast<double>(new_height) / height;
  PinholeCamera c = *this;
  c.fx = fx * sx;
  c.fy = fy * sy;
  c.cx = (cx + 0.5) * sx - 0.5;
  c.cy = (cy + 0.5) * sy - 0.5;
  c.width = new_width;
  c.height = new_height;
  return c;
}

std::string PinholeCamera::ToString() const {
  std::ostringstream s;
  s << width << "x" << height << " fx=" << fx << " fy=" << fy << " cx=" << cx << " cy=" << cy;
  if (!distortion.IsZero())
    s << " k1=" << distortion.k1 << " k2=" << distortion.k2 << " p1=" << distortion.p1
      << " p2=" << distortion.p2 << " k3=" << distortion.k3;
  return s.str();
}

}  // namespace camloc
