// Helpers shared by the point-cloud readers and writers of core/io (not a public API).
#pragma once

#include <cmath>
#include <cstddef>
#include <string>

#include "core/base/status.h"
#include "core/geometry/point_cloud.h"

namespace camloc::io::internal {

constexpr size_t kChunkBytes = 4 << 20;  // read buffer for binary data

// Appends a point unless one of its values is NaN or infinite. Returns false when dropped.
inline bool AddPoint(PointCloud* cloud, double x, double y, double z, double intensity,
                     bool with_intensity) {
  const float fx = static_cast<float>(x), fy = static_cast<float>(y), fz = static_cast<float>(z);
  const float fi = static_cast<float>(intensity);
  if (!std::isfinite(fx) || !std::isfinite(fy) || !std::isfinite(fz) ||
      (with_intensity && !std::isfinite(fi)))
    return false;
  cloud->xyz.emplace_back(fx, fy, fz);
  if (with_intensity) cloud->intensity.push_back(fi);
  return true;
}

inline Status CheckCloud(const std::string& path, const PointCloud& cloud) {
  if (cloud.has_intensity() && cloud.intensity.size() != cloud.size())
    return Status::Error(path + ": not written: " + std::to_string(cloud.size()) + " points but " +
                         std::to_string(cloud.intensity.size()) + " intensities");
  return Status::Ok();
}

}  // namespace camloc::io::internal
