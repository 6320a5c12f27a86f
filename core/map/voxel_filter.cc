#include "core/map/voxel_filter.h"

#include <cmath>

#include "core/map/grid_key.h"

namespace camloc::map {

PointCloud VoxelDownsample(const PointCloud& cloud, double voxel_m) {
  CAMLOC_CHECK(std::isfinite(voxel_m) && voxel_m > 0, "voxel size must be > 0 m, got ", voxel_m);
  CAMLOC_CHECK(!cloud.has_intensity() || cloud.intensity.size() == cloud.size(),
               "intensity count ", cloud.intensity.size(), " != point count ", cloud.size());
  auto grid = internal::MakeGrid(cloud, voxel_m, "voxel filter");
  CAMLOC_CHECK(grid.ok(), grid.message());
  std::vector<uint64_t> keys = internal::CellKeys(cloud, *grid);
  std::vector<uint32_t> order;
  internal::RadixSort(&keys, &order);
  PointCloud out;
  const bool with_i = cloud.has_intensity();
  const size_t n = static_cast<size_t>(grid->finite_points);  // invalid keys sort last
  for (size_t i = 0; i < n;) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    double isum = 0;
    size_t j = i;
    for (; j < n && keys[j] == keys[i]; ++j) {
      sum += cloud.xyz[order[j]].cast<double>();
      if (with_i) isum += cloud.intensity[order[j]];
    }
    const double cnt = static_cast<double>(j - i);
    out.xyz.push_back((sum / cnt).cast<float>());
    if (with_i) out.intensity.push_back(static_cast<float>(isum / cnt));
    i = j;
  }
  return out;
}

}  // namespace camloc::map
