// Helpers shared by the point-cloud readers and writers of core/io (not a public API).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "core/base/progress.h"
#include "core/base/status.h"
#include "core/geometry/point_cloud.h"
#include "core/io/point_cloud_io.h"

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

constexpr size_t kMaxHeaderBytes = 1 << 20;  // a longer "header" is not a header

inline bool IsIntensityName(const std::string& name) {
  return name == "intensity" || name == "scalar_intensity" || name == "reflectance" ||
         name == "scalar_Intensity" || name == "Intensity" || name == "remission";
}

// One scalar field of a point record.
struct Field {
  std::string name;
  char type = 'F';  // 'F' float, 'I' signed, 'U' unsigned
  int size = 4;     // bytes
  int count = 1;
  size_t offset = 0;  // bytes from the start of the record (or of its block, compressed)
};

inline double ReadScalar(const uint8_t* p, char type, int size) {
  switch (type) {
    case 'F':
      if (size == 4) { float v; std::memcpy(&v, p, 4); return v; }
      { double v; std::memcpy(&v, p, 8); return v; }
    case 'I':
      switch (size) {
        case 1: { int8_t v; std::memcpy(&v, p, 1); return v; }
        case 2: { int16_t v; std::memcpy(&v, p, 2); return v; }
        case 4: { int32_t v; std::memcpy(&v, p, 4); return v; }
        default: { int64_t v; std::memcpy(&v, p, 8); return static_cast<double>(v); }
      }
    default:
      switch (size) {
        case 1: return *p;
        case 2: { uint16_t v; std::memcpy(&v, p, 2); return v; }
        case 4: { uint32_t v; std::memcpy(&v, p, 4); return v; }
        default: { uint64_t v; std::memcpy(&v, p, 8); return static_cast<double>(v); }
      }
  }
}

// Where x, y, z and intensity sit in a record; -1 when absent.
struct Layout {
  int x = -1, y = -1, z = -1, intensity = -1;
  bool has_xyz() const { return x >= 0 && y >= 0 && z >= 0; }
};

inline Layout FindLayout(const std::vector<Field>& fields) {
  Layout l;
  for (int i = 0; i < static_cast<int>(fields.size()); ++i) {
    const std::string& n = fields[i].name;
    if (n == "x" && l.x < 0) l.x = i;
    else if (n == "y" && l.y < 0) l.y = i;
    else if (n == "z" && l.z < 0) l.z = i;
    else if (IsIntensityName(n) && l.intensity < 0) l.intensity = i;
  }
  return l;
}

inline Status Cancelled(const std::string& path) {
  return Status::Error(path + ": cancelled");
}

struct Converter {
  const std::vector<Field>* fields;
  Layout layout;
  bool with_intensity;
  // Record at p, fields at their offsets (AoS).
  bool Add(PointCloud* cloud, const uint8_t* p) const {
    const Field& fx = (*fields)[layout.x];
    const Field& fy = (*fields)[layout.y];
    const Field& fz = (*fields)[layout.z];
    double i = 0;
    if (with_intensity) {
      const Field& fi = (*fields)[layout.intensity];
      i = ReadScalar(p + fi.offset, fi.type, fi.size);
    }
    return AddPoint(cloud, ReadScalar(p + fx.offset, fx.type, fx.size),
                    ReadScalar(p + fy.offset, fy.type, fy.size),
                    ReadScalar(p + fz.offset, fz.type, fz.size), i, with_intensity);
  }
};

// PLY (ascii and binary) through PCL's reader, its header checked here first (ply_io.cc).
Result<PointCloud> ReadPly(const std::string& path, PointCloudFileInfo* info, Progress* progress);

}  // namespace camloc::io::internal
