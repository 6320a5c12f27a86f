#include "app/picking.h"

#include <cmath>
#include <cstdio>

namespace camloc::app {

void ProjectPick(const PinholeCamera& camera, const Pose& world_from_camera, PickedPoint* p) {
  const Eigen::Vector3d pc = world_from_camera.Inverse() * p->world;
  p->range_m = pc.norm();
  p->depth_m = pc.z();
  p->pixel.reset();
  Eigen::Vector2d uv;
  if (pc.z() > 1e-6 && camera.ProjectToImage(pc, &uv)) p->pixel = uv;
}

std::optional<PickedPoint> PickPixel(const cv::Mat& depth, const cv::Mat& intensity, const PinholeCamera& camera,
                                     const Pose& world_from_camera, int x, int y, int radius_px) {
  if (depth.empty() || depth.type() != CV_32FC1 || x < 0 || y < 0 || x >= depth.cols || y >= depth.rows)
    return std::nullopt;
  int best_x = -1, best_y = -1;
  int best_d2 = radius_px * radius_px + 1;
  for (int dy = -radius_px; dy <= radius_px; ++dy) {
    const int v = y + dy;
    if (v < 0 || v >= depth.rows) continue;
    const float* row = depth.ptr<float>(v);
    for (int dx = -radius_px; dx <= radius_px; ++dx) {
      const int u = x + dx;
      if (u < 0 || u >= depth.cols || !(row[u] > 0)) continue;
      const int d2 = dx * dx + dy * dy;
      if (d2 < best_d2) {
        best_d2 = d2;
        best_x = u;
        best_y = v;
      }
    }
  }
  if (best_x < 0) return std::nullopt;
  PickedPoint p;
  const double z = depth.at<float>(best_y, best_x);
  p.world = world_from_camera * camera.Unproject(Eigen::Vector2d(best_x, best_y), z);
  if (!intensity.empty() && intensity.type() == CV_32FC1 && intensity.size() == depth.size())
    p.intensity = intensity.at<float>(best_y, best_x);
  ProjectPick(camera, world_from_camera, &p);
  return p;
}

void Measurement::Add(const PickedPoint& p) {
  if (!a_ || b_) {
    a_ = p;
    b_.reset();
  } else {
    b_ = p;
  }
}

void Measurement::Clear() {
  a_.reset();
  b_.reset();
}

std::optional<double> Measurement::distance_m() const {
  if (!a_ || !b_) return std::nullopt;
  return (a_->world - b_->world).norm();
}

std::string DescribePick(const PickedPoint& p) {
  char buf[200];
  int n = std::snprintf(buf, sizeof buf, "(%.2f, %.2f, %.2f) m, range %.2f m", p.world.x(), p.world.y(), p.world.z(),
                        p.range_m);
  if (p.intensity && n < static_cast<int>(sizeof buf))
    n += std::snprintf(buf + n, sizeof buf - n, ", intensity %.3f", *p.intensity);
  if (p.pixel && n < static_cast<int>(sizeof buf))
    std::snprintf(buf + n, sizeof buf - n, ", pixel (%.1f, %.1f)", p.pixel->x(), p.pixel->y());
  else if (n < static_cast<int>(sizeof buf))
    std::snprintf(buf + n, sizeof buf - n, p.depth_m <= 0 ? ", behind the camera" : ", outside the image");
  return buf;
}

std::string Measurement::Describe() const {
  std::string s;
  if (a_) s = "A " + DescribePick(*a_);
  if (b_) s += " | B " + DescribePick(*b_);
  if (auto d = distance_m()) {
    char buf[48];
    std::snprintf(buf, sizeof buf, " | A-B %.3f m", *d);
    s += buf;
  }
  return s;
}

}  // namespace camloc::app
