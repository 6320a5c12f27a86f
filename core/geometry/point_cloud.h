// The sparse map and LiDAR scans: xyz (metres, float) plus optional intensity.
// Structure of arrays so that a 50 M-point map costs 16 bytes a point and nothing more.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <limits>
#include <vector>

namespace camloc {

struct PointCloud {
  std::vector<Eigen::Vector3f> xyz;  // frame named by the owner (world, lidar)
  std::vector<float> intensity;      // empty when the source has none, else xyz.size()

  size_t size() const { return xyz.size(); }
  bool empty() const { return xyz.empty(); }
  bool has_intensity() const { return !intensity.empty(); }
  void reserve(size_t n, bool with_intensity) {
    xyz.reserve(n);
    if (with_intensity) intensity.reserve(n);
  }
  void clear() { xyz.clear(); intensity.clear(); }
  // Axis-aligned bounds; min > max when empty.
  void Bounds(Eigen::Vector3f* min, Eigen::Vector3f* max) const {
    *min = Eigen::Vector3f::Constant(std::numeric_limits<float>::max());
    *max = Eigen::Vector3f::Constant(std::numeric_limits<float>::lowest());
    for (const auto& p : xyz) {
      *min = min->cwiseMin(p);
      *max = max->cwiseMax(p);
    }
  }
};

}  // namespace camloc
