#include "core/map/tiled_map.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "tests/testing/testing.h"

namespace camloc::map {
namespace {

PointCloud RandomCloud(std::mt19937_64& rng, int n, float extent, bool with_intensity) {
  std::uniform_real_distribution<float> u(-extent, extent);
  PointCloud c;
  for (int i = 0; i < n; ++i) {
    c.xyz.emplace_back(u(rng), u(rng), 0.2f * u(rng));
    if (with_intensity) c.intensity.push_back(static_cast<float>(i));
  }
  return c;
}

bool BoxContains(const Aabb& b, const Eigen::Vector3f& p) {
  return (p.array() >= b.min.array()).all() && (p.array() <= b.max.array()).all();
}

TEST(TiledMap, TilesPartitionThePointsAndBoundThem) {
  std::mt19937_64 rng(1);
  PointCloud cloud = RandomCloud(rng, 20000, 30.0f, true);
  MapIndexOptions opt;
  opt.tile_size_m = 3.0;
  opt.tiles_per_block = 4;
  opt.keep_original_index = true;
  auto m = TiledMap::Build(cloud, opt);
  ASSERT_TRUE(m.ok()) << m.message();
  ASSERT_EQ(m->size(), cloud.size());
  // Tiles cover [0, n) contiguously, each box holds its points and spans at most a tile.
  uint32_t next = 0;
  for (const auto& t : m->tiles()) {
    EXPECT_EQ(t.begin, next);
    EXPECT_GT(t.end, t.begin);
    next = t.end;
    for (uint32_t i = t.begin; i < t.end; ++i) EXPECT_TRUE(BoxContains(t.box, m->points().xyz[i]));
    EXPECT_TRUE(((t.box.max - t.box.min).array() <= 3.0f + 1e-4f).all());
  }
  EXPECT_EQ(next, cloud.size());
  // Blocks cover the tiles contiguously and bound them.
  uint32_t next_tile = 0;
  for (const auto& b : m->blocks()) {
    EXPECT_EQ(b.tile_begin, next_tile);
    next_tile = b.tile_end;
    for (uint32_t t = b.tile_begin; t < b.tile_end; ++t) {
      EXPECT_TRUE(BoxContains(b.box, m->tiles()[t].box.min));
      EXPECT_TRUE(BoxContains(b.box, m->tiles()[t].box.max));
    }
    EXPECT_TRUE(((b.box.max - b.box.min).array() <= 12.0f + 1e-3f).all());
  }
  EXPECT_EQ(next_tile, m->tiles().size());
  EXPECT_LT(m->blocks().size(), m->tiles().size());
  // Reordering is a permutation that carries the intensity along.
  std::vector<int> seen(cloud.size(), 0);
  for (size_t i = 0; i < m->size(); ++i) {
    const uint32_t o = m->original_index()[i];
    ++seen[o];
    EXPECT_EQ(m->points().xyz[i], cloud.xyz[o]);
    EXPECT_EQ(m->points().intensity[i], cloud.intensity[o]);
  }
  for (int s : seen) EXPECT_EQ(s, 1);
}

TEST(TiledMap, DropsNonFinitePoints) {
  PointCloud c;
  c.xyz = {{0, 0, 0}, {NAN, 0, 0}, {1, 2, 3}, {0, INFINITY, 0}};
  auto m = TiledMap::Build(c);
  ASSERT_TRUE(m.ok());
  EXPECT_EQ(m->size(), 2u);
  EXPECT_EQ(m->dropped_non_finite(), 2u);
}

TEST(TiledMap, EmptyCloudGivesEmptyIndex) {
  auto m = TiledMap::Build(PointCloud{});
  ASSERT_TRUE(m.ok());
  EXPECT_TRUE(m->empty());
  EXPECT_TRUE(m->tiles().empty());
}

TEST(TiledMap, RejectsBadOptionsAndHugeExtents) {
  PointCloud c;
  c.xyz = {{0, 0, 0}, {1e7f, 0, 0}};
  MapIndexOptions bad;
  bad.tile_size_m = 0;
  EXPECT_FALSE(TiledMap::Build(c, bad).ok());
  bad = {};
  bad.tiles_per_block = 3;
  EXPECT_FALSE(TiledMap::Build(c, bad).ok());
  MapIndexOptions small;
  small.tile_size_m = 1.0;  // 1e7 cells along x
  auto m = TiledMap::Build(c, small);
  ASSERT_FALSE(m.ok());
  EXPECT_NE(m.message().find("axis x"), std::string::npos) << m.message();
}

TEST(Frustum, TestClassifiesBoxes) {
  const PinholeCamera cam(500, 500, 319.5, 239.5, 640, 480);
  const Frustum f = Frustum::FromCamera(cam, Pose::Identity(), 0.5, 50.0, 0.0);
  Aabb inside, outside, straddle, behind;
  inside.Extend(Eigen::Vector3f(-0.1f, -0.1f, 5));
  inside.Extend(Eigen::Vector3f(0.1f, 0.1f, 6));
  outside.Extend(Eigen::Vector3f(20, 0, 5));  // x/z = 4, far outside the field of view
  outside.Extend(Eigen::Vector3f(21, 1, 6));
  straddle.Extend(Eigen::Vector3f(-1, -1, 40));
  straddle.Extend(Eigen::Vector3f(1, 1, 60));  // crosses the far plane
  behind.Extend(Eigen::Vector3f(-1, -1, -5));
  behind.Extend(Eigen::Vector3f(1, 1, -1));
  EXPECT_EQ(f.Test(inside), Overlap::kInside);
  EXPECT_EQ(f.Test(outside), Overlap::kOutside);
  EXPECT_EQ(f.Test(straddle), Overlap::kPartial);
  EXPECT_EQ(f.Test(behind), Overlap::kOutside);
  EXPECT_EQ(f.Test(Aabb{}), Overlap::kOutside);
}

TEST(TiledMap, CollectTilesKeepsEveryPointInTheFrustum) {
  std::mt19937_64 rng(7);
  PointCloud cloud = RandomCloud(rng, 50000, 60.0f, false);
  auto m = TiledMap::Build(cloud);
  ASSERT_TRUE(m.ok());
  const PinholeCamera cam(400, 400, 159.5, 119.5, 320, 240);
  for (int trial = 0; trial < 20; ++trial) {
    const Pose camera_from_world = testing::RandomPose(rng, 40.0);
    const Frustum f = Frustum::FromCamera(cam, camera_from_world, 0.2, 30.0, 1.0);
    std::vector<uint32_t> tiles;
    std::vector<uint8_t> inside;
    const int64_t pts = m->CollectTiles(f, &tiles, &inside);
    std::vector<uint8_t> in_tile(m->size(), 0), wholly(m->size(), 0);
    int64_t sum = 0;
    for (size_t k = 0; k < tiles.size(); ++k) {
      const auto& t = m->tiles()[tiles[k]];
      sum += t.end - t.begin;
      for (uint32_t i = t.begin; i < t.end; ++i) {
        in_tile[i] = 1;
        wholly[i] = inside[k];
      }
    }
    EXPECT_EQ(sum, pts);
    int64_t in_frustum = 0;
    for (size_t i = 0; i < m->size(); ++i) {
      const bool c = f.Contains(m->points().xyz[i].cast<double>());
      in_frustum += c;
      if (c) EXPECT_TRUE(in_tile[i]) << "trial " << trial << " point " << i;
      if (wholly[i]) EXPECT_TRUE(c) << "trial " << trial << " point " << i;
    }
    EXPECT_LE(in_frustum, pts);
    EXPECT_LT(pts, static_cast<int64_t>(m->size()));  // culling removed something
  }
}

}  // namespace
}  // namespace camloc::map
