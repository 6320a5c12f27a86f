// Internal to core/map: integer cell coordinates of points on a regular grid and a radix
// sort of 64-bit keys, shared by the tiled index and the voxel filter.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/base/status.h"
#include "core/geometry/point_cloud.h"

namespace camloc::map::internal {

// Cells of edge `cell_m`: cell = floor((p - origin) / cell_m).
// Points with a non-finite coordinate get key kInvalidKey. Each axis may hold at most
// 2^21 cells above the origin; the key is then x << 42 | y << 21 | z.
constexpr uint64_t kInvalidKey = ~uint64_t{0};
constexpr int kBitsPerAxis = 21;

// Cell grid for `cloud`, cells aligned to multiples of cell_m (the origin is the finite
// minimum rounded down to a multiple). Fails when the extent
// needs more than 2^21 cells per axis.
struct Grid {
  Eigen::Vector3d origin{0, 0, 0};
  double cell_m = 1;
  Eigen::Vector3i cells{0, 0, 0};  // number of cells per axis
  int64_t finite_points = 0;
};
Result<Grid> MakeGrid(const PointCloud& cloud, double cell_m, const char* what);

// Cell coordinates of every point (x, y, z in the low 21-bit fields of the key).
std::vector<uint64_t> CellKeys(const PointCloud& cloud, const Grid& grid);

inline uint64_t PackKey(uint64_t x, uint64_t y, uint64_t z) {
  return (x << (2 * kBitsPerAxis)) | (y << kBitsPerAxis) | z;
}
inline void UnpackKey(uint64_t key, uint32_t* x, uint32_t* y, uint32_t* z) {
  const uint64_t m = (uint64_t{1} << kBitsPerAxis) - 1;
  *x = static_cast<uint32_t>((key >> (2 * kBitsPerAxis)) & m);
  *y = static_cast<uint32_t>((key >> kBitsPerAxis) & m);
  *z = static_cast<uint32_t>(key & m);
}

// Stable LSD radix sort of keys (8-bit digits, passes where every key has the same digit
// are skipped); `order` receives the permutation (order[i] = old index of the i-th key).
// keys are sorted in place.
void RadixSort(std::vector<uint64_t>* keys, std::vector<uint32_t>* order);

}  // namespace camloc::map::internal
