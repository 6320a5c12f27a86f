#include "core/map/grid_key.h"

#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

namespace camloc::map::internal {

Result<Grid> MakeGrid(const PointCloud& cloud, double cell_m, const char* what) {
  Grid g;
  g.cell_m = cell_m;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::max());
  Eigen::Vector3d hi = Eigen::Vector3d::Constant(std::numeric_limits<double>::lowest());
  for (const auto& p : cloud.xyz) {
    if (!p.allFinite()) continue;
    ++g.finite_points;
    const Eigen::Vector3d q = p.cast<double>();
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  if (g.finite_points == 0) return g;
  // Cells aligned to multiples of cell_m, so that clouds sharing a frame share cells.
  for (int k = 0; k < 3; ++k) g.origin[k] = std::floor(lo[k] / cell_m) * cell_m;
  const double limit = static_cast<double>(uint64_t{1} << kBitsPerAxis);
  for (int k = 0; k < 3; ++k) {
    const double n = std::floor((hi[k] - g.origin[k]) / cell_m) + 1;
    if (!(n <= limit)) {
      std::ostringstream e;
      e << what << ": the cloud spans " << (hi[k] - lo[k]) << " m along axis " << "xyz"[k]
        << ", more than " << static_cast<uint64_t>(limit) << " cells of " << cell_m
        << " m; use a larger cell size or remove outlying points";
      return Result<Grid>::Error(e.str());
    }
    g.cells[k] = static_cast<int>(n);
  }
  return g;
}

std::vector<uint64_t> CellKeys(const PointCloud& cloud, const Grid& grid) {
  std::vector<uint64_t> keys(cloud.size());
  const double inv = 1.0 / grid.cell_m;
  for (size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3f& p = cloud.xyz[i];
    if (!p.allFinite()) {
      keys[i] = kInvalidKey;
      continue;
    }
    uint64_t c[3];
    for (int k = 0; k < 3; ++k) {
      const double f = std::floor((p[k] - grid.origin[k]) * inv);
      // Clamp the rounding of the last cell.
      c[k] = static_cast<uint64_t>(std::min<double>(std::max(f, 0.0), grid.cells[k] - 1));
    }
    keys[i] = PackKey(c[0], c[1], c[2]);
  }
  return keys;
}

void RadixSort(std::vector<uint64_t>* keys_io, std::vector<uint32_t>* order_out) {
  std::vector<uint64_t>& keys = *keys_io;
  const size_t n = keys.size();
  std::vector<uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  // All eight histograms in one read.
  std::vector<std::array<uint32_t, 256>> hist(8);
  for (auto& h : hist) h.fill(0);
  for (uint64_t k : keys)
    for (int d = 0; d < 8; ++d) ++hist[d][(k >> (8 * d)) & 0xff];
  std::vector<uint64_t> keys_tmp(n);
  std::vector<uint32_t> order_tmp(n);
  for (int d = 0; d < 8; ++d) {
    auto& h = hist[d];
    bool trivial = false;
    for (uint32_t c : h)
      if (c == n) trivial = true;
    if (trivial || n == 0) continue;
    std::array<uint32_t, 256> offset;
    uint32_t sum = 0;
    for (int b = 0; b < 256; ++b) {
      offset[b] = sum;
      sum += h[b];
    }
    const int shift = 8 * d;
    for (size_t i = 0; i < n; ++i) {
      const uint32_t pos = offset[(keys[i] >> shift) & 0xff]++;
      keys_tmp[pos] = keys[i];
      order_tmp[pos] = order[i];
    }
    keys.swap(keys_tmp);
    order.swap(order_tmp);
  }
  *order_out = std::move(order);
}

}  // namespace camloc::map::internal
