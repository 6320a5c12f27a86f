// Point clouds: PCD (ascii, binary, binary_compressed) and PLY through PCL, KITTI .bin
// (float32 x, y, z, intensity, little endian). Intensity is kept when the file has it
// (PLY names "intensity", "scalar_intensity", "reflectance" are mapped). Points with a
// NaN or infinite coordinate or intensity are dropped and counted.
//
// Memory: PCD ascii and binary and KITTI .bin are read straight into the PointCloud (a
// 4 MiB read buffer besides), so a map costs its 16 bytes a point. PCD binary_compressed
// also needs its compressed and uncompressed blocks while decoding (PCL's LZF); PLY goes
// through PCL's reader, which holds a second copy (PCLPointCloud2) until conversion ends.
// Progress is reported in points; a cancel returns an error "<file>: cancelled".
#pragma once

#include <string>
#include <vector>

#include "core/base/progress.h"
#include "core/base/status.h"
#include "core/geometry/point_cloud.h"

namespace camloc::io {

struct PointCloudFileInfo {
  std::string format;               // "pcd-ascii", "pcd-binary", "pcd-binary_compressed", "ply", "kitti-bin"
  std::vector<std::string> fields;  // as named in the file
  size_t points_in_file = 0;
  size_t dropped_non_finite = 0;
};

Result<PointCloud> ReadPointCloud(const std::string& path, PointCloudFileInfo* info = nullptr,
                                  Progress* progress = nullptr);
Result<PointCloud> ReadKittiBin(const std::string& path, PointCloudFileInfo* info = nullptr);

enum class PcdEncoding { kAscii, kBinary, kBinaryCompressed };
// Fields x y z (and intensity when present), float32. Atomic (temporary file + rename).
Status WritePcd(const std::string& path, const PointCloud& cloud,
                PcdEncoding encoding = PcdEncoding::kBinary);
Status WriteKittiBin(const std::string& path, const PointCloud& cloud);

}  // namespace camloc::io
