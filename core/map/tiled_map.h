// The map as a spatial index for rendering: points reordered by cubic tile so that a
// tile is a contiguous range, tiles grouped into blocks (tiles_per_block^3 tiles) so
// that a frustum query first tests a few block boxes, then the tiles of the blocks it
// touches. Built once per map; read-only and safe to share between threads afterwards.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "core/base/progress.h"
#include "core/base/status.h"
#include "core/geometry/point_cloud.h"
#include "core/map/frustum.h"

namespace camloc::map {

struct MapIndexOptions {
  double tile_size_m = 2.0;  // edge of a cubic tile, metres
  int tiles_per_block = 8;   // block edge in tiles: 1, 2, 4, 8 or 16
  bool keep_original_index = false;  // fill TiledMap::original_index()

  Status Check() const;
};

class TiledMap {
 public:
  struct Tile {
    Aabb box;              // tight bounds of the tile's points, map frame
    uint32_t begin = 0;    // points()[begin, end)
    uint32_t end = 0;
  };
  struct Block {
    Aabb box;                  // union of its tiles' boxes
    uint32_t tile_begin = 0;   // tiles()[tile_begin, tile_end)
    uint32_t tile_end = 0;
  };

  TiledMap() = default;

  // Points with a non-finite coordinate are dropped (counted in dropped_non_finite()).
  // Fails on bad options, on more than 2^32 - 1 points, or when the extent needs more
  // than 2^21 tiles per axis. An empty cloud gives an empty index.
  static Result<TiledMap> Build(const PointCloud& cloud_map, const MapIndexOptions& options = {},
                                Progress* progress = nullptr);

  // The points, map frame, reordered: tile t holds [tiles()[t].begin, tiles()[t].end).
  const PointCloud& points() const { return points_; }
  const std::vector<Tile>& tiles() const { return tiles_; }
  const std::vector<Block>& blocks() const { return blocks_; }
  const Aabb& bounds() const { return bounds_; }
  const MapIndexOptions& options() const { return options_; }
  size_t size() const { return points_.size(); }
  bool empty() const { return points_.empty(); }
  size_t dropped_non_finite() const { return dropped_non_finite_; }
  // points()[i] is point original_index()[i] of the cloud given to Build (empty unless
  // options.keep_original_index).
  const std::vector<uint32_t>& original_index() const { return original_index_; }

  // Replaces *tiles with the indices (increasing) of the tiles whose box overlaps the
  // frustum, and *inside (when given) with 1 where the tile lies wholly inside it.
  // Returns the number of points in those tiles.
  int64_t CollectTiles(const Frustum& frustum, std::vector<uint32_t>* tiles,
                       std::vector<uint8_t>* inside = nullptr) const;

 private:
  PointCloud points_;
  std::vector<Tile> tiles_;
  std::vector<Block> blocks_;
  Aabb bounds_;
  MapIndexOptions options_;
  size_t dropped_non_finite_ = 0;
  std::vector<uint32_t> original_index_;
};

}  // namespace camloc::map
