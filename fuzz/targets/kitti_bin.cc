// KITTI velodyne .bin scans (core/io/point_cloud_io.h), directly and through ReadPointCloud.
#include "fuzz/targets/point_cloud_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  namespace fz = camloc::fuzz;
  const std::string path = fz::WriteTemp("scan.bin", fz::AsText(data, size));
  camloc::io::PointCloudFileInfo info;
  fz::CheckCloud(camloc::io::ReadKittiBin(path, &info), info, path);
  fz::ReadAndCheck(path);
  return 0;
}
