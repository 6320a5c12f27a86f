// KITTI velodyne scans: float32 x, y, z, intensity per point, little endian, no header.
#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

#include "core/io/io_util.h"
#include "core/io/point_cloud_io.h"
#include "core/io/point_cloud_util.h"

namespace camloc::io {

namespace fs = std::filesystem;
using internal::AddPoint;
using internal::CheckCloud;
using internal::kChunkBytes;

Result<PointCloud> ReadKittiBin(const std::string& path, PointCloudFileInfo* info) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) return Result<PointCloud>::Error(path + ": is a directory, expected a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) return Result<PointCloud>::Error(path + ": cannot open: " + std::strerror(errno));
  const uintmax_t bytes = fs::file_size(path, ec);
  if (ec) return Result<PointCloud>::Error(path + ": cannot get the file size: " + ec.message());
  if (bytes == 0) return Result<PointCloud>::Error(path + ": empty file, expected KITTI float32 x, y, z, intensity records");
  if (bytes % 16 != 0)
    return Result<PointCloud>::Error(path + ": size " + std::to_string(bytes) +
                                     " bytes is not a multiple of 16 (float32 x, y, z, intensity "
                                     "per point): truncated, or not a KITTI scan (" +
                                     std::to_string(bytes % 16) + " bytes left after " +
                                     std::to_string(bytes / 16) + " points)");
  const size_t n = static_cast<size_t>(bytes / 16);
  PointCloud cloud;
  cloud.reserve(n, true);
  std::vector<float> buf(std::min<size_t>(n, kChunkBytes / 16) * 4);
  size_t done = 0, dropped = 0;
  while (done < n) {
    const size_t m = std::min(n - done, buf.size() / 4);
    in.read(reinterpret_cast<char*>(buf.data()), static_cast<std::streamsize>(m * 16));
    if (static_cast<size_t>(in.gcount()) != m * 16)
      return Result<PointCloud>::Error(path + ": read error at byte offset " + std::to_string(done * 16));
    for (size_t k = 0; k < m; ++k) {
      const float* p = &buf[4 * k];
      if (!AddPoint(&cloud, p[0], p[1], p[2], p[3], true)) ++dropped;
    }
    done += m;
  }
  if (info) {
    info->format = "kitti-bin";
    info->fields = {"x", "y", "z", "intensity"};
    info->points_in_file = n;
    info->dropped_non_finite = dropped;
  }
  return cloud;
}

Status WriteKittiBin(const std::string& path, const PointCloud& cloud) {
  CAMLOC_RETURN_IF_ERROR(CheckCloud(path, cloud));
  return internal::WriteFileAtomic(
      path,
      [&](std::ostream& out) -> Status {
        std::vector<float> buf;
        const size_t chunk = 1 << 16;
        for (size_t b = 0; b < cloud.size(); b += chunk) {
          const size_t e = std::min(cloud.size(), b + chunk);
          buf.clear();
          for (size_t k = b; k < e; ++k) {
            buf.insert(buf.end(), cloud.xyz[k].data(), cloud.xyz[k].data() + 3);
            buf.push_back(cloud.has_intensity() ? cloud.intensity[k] : 0.0f);
          }
          out.write(reinterpret_cast<const char*>(buf.data()),
                    static_cast<std::streamsize>(buf.size() * sizeof(float)));
        }
        return Status::Ok();
      },
      /*binary=*/true);
}

}  // namespace camloc::io
