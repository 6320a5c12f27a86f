#include "core/map/tiled_map.h"

#include <cmath>
#include <limits>
#include <sstream>

#include "core/map/grid_key.h"

namespace camloc::map {

Status MapIndexOptions::Check() const {
  if (!(std::isfinite(tile_size_m) && tile_size_m > 0))
    return Status::Error("map index: tile_size_m must be a positive number of metres, got " +
                         std::to_string(tile_size_m));
  if (tiles_per_block != 1 && tiles_per_block != 2 && tiles_per_block != 4 &&
      tiles_per_block != 8 && tiles_per_block != 16)
    return Status::Error("map index: tiles_per_block must be 1, 2, 4, 8 or 16, got " +
                         std::to_string(tiles_per_block));
  return Status::Ok();
}

Result<TiledMap> TiledMap::Build(const PointCloud& cloud, const MapIndexOptions& options,
                                 Progress* progress) {
  CAMLOC_RETURN_IF_ERROR(options.Check());
  if (cloud.has_intensity() && cloud.intensity.size() != cloud.size()) {
    std::ostringstream e;
    e << "map index: the cloud has " << cloud.size() << " points but " << cloud.intensity.size()
      << " intensities";
    return Result<TiledMap>::Error(e.str());
  }
  if (cloud.size() > std::numeric_limits<uint32_t>::max() - 1)
    return Result<TiledMap>::Error("map index: more than 2^32 - 2 points (" +
                                   std::to_string(cloud.size()) + ")");
  TiledMap m;
  m.options_ = options;
  auto grid = internal::MakeGrid(cloud, options.tile_size_m, "map index");
  if (!grid.ok()) return grid.status();
  if (progress) progress->Report(1, 4, "indexing map: tile keys");
  std::vector<uint64_t> keys = internal::CellKeys(cloud, *grid);
  // Block-major keys: block coordinates (21 - lb bits per axis), then the tile inside it.
  int lb = 0;
  while ((1 << lb) < options.tiles_per_block) ++lb;
  const int bb = internal::kBitsPerAxis - lb;
  const uint32_t local_mask = (1u << lb) - 1;
  for (uint64_t& k : keys) {
    if (k == internal::kInvalidKey) continue;
    uint32_t x, y, z;
    internal::UnpackKey(k, &x, &y, &z);
    const uint64_t block = ((uint64_t{x >> lb} << bb | (y >> lb)) << bb) | (z >> lb);
    const uint64_t local = ((uint64_t{x & local_mask} << lb | (y & local_mask)) << lb) |
                           (z & local_mask);
    k = (block << (3 * lb)) | local;
  }
  if (progress) {
    if (progress->Cancelled()) return Result<TiledMap>::Error("map index: cancelled");
    progress->Report(2, 4, "indexing map: sorting");
  }
  std::vector<uint32_t> order;
  internal::RadixSort(&keys, &order);
  if (progress) progress->Report(3, 4, "indexing map: reordering");

  const size_t n_valid = static_cast<size_t>(grid->finite_points);
  m.dropped_non_finite_ = cloud.size() - n_valid;  // invalid keys sort last
  m.points_.xyz.resize(n_valid);
  if (cloud.has_intensity()) m.points_.intensity.resize(n_valid);
  if (options.keep_original_index) m.original_index_.assign(order.begin(), order.begin() + n_valid);
  for (size_t i = 0; i < n_valid; ++i) {
    m.points_.xyz[i] = cloud.xyz[order[i]];
    if (cloud.has_intensity()) m.points_.intensity[i] = cloud.intensity[order[i]];
  }
  // Runs of equal keys are tiles, runs of equal block parts are blocks.
  for (size_t i = 0; i < n_valid;) {
    size_t j = i;
    Tile t;
    t.begin = static_cast<uint32_t>(i);
    while (j < n_valid && keys[j] == keys[i]) t.box.Extend(m.points_.xyz[j++]);
    t.end = static_cast<uint32_t>(j);
    const uint64_t block = keys[i] >> (3 * lb);
    if (m.blocks_.empty() || (keys[m.tiles_[m.blocks_.back().tile_begin].begin] >> (3 * lb)) != block) {
      Block b;
      b.tile_begin = b.tile_end = static_cast<uint32_t>(m.tiles_.size());
      m.blocks_.push_back(b);
    }
    m.blocks_.back().box.Extend(t.box);
    m.blocks_.back().tile_end = static_cast<uint32_t>(m.tiles_.size() + 1);
    m.bounds_.Extend(t.box);
    m.tiles_.push_back(t);
    i = j;
  }
  if (progress) progress->Report(4, 4, "indexing map");
  return m;
}

int64_t TiledMap::CollectTiles(const Frustum& frustum, std::vector<uint32_t>* tiles,
                               std::vector<uint8_t>* inside) const {
  tiles->clear();
  if (inside) inside->clear();
  int64_t points = 0;
  for (const Block& b : blocks_) {
    const Overlap ob = frustum.Test(b.box);
    if (ob == Overlap::kOutside) continue;
    for (uint32_t t = b.tile_begin; t < b.tile_end; ++t) {
      const Overlap ot = ob == Overlap::kInside ? Overlap::kInside : frustum.Test(tiles_[t].box);
      if (ot == Overlap::kOutside) continue;
      tiles->push_back(t);
      if (inside) inside->push_back(ot == Overlap::kInside ? 1 : 0);
      points += tiles_[t].end - tiles_[t].begin;
    }
  }
  return points;
}

}  // namespace camloc::map
