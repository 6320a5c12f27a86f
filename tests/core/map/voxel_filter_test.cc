#include "core/map/voxel_filter.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "core/base/status.h"

namespace camloc::map {
namespace {

TEST(VoxelDownsample, AveragesPointsAndIntensityPerVoxel) {
  PointCloud c;
  // Voxels of 1 m with boundaries at integer metres.
  c.xyz = {{0.1f, 0.1f, 0.1f}, {0.3f, 0.5f, 0.9f}, {0.2f, 0.3f, 0.2f},  // voxel (0,0,0)
           {1.5f, 0.5f, 0.5f},                                        // voxel (1,0,0)
           {3.2f, 2.1f, 0.0f}, {3.8f, 2.9f, 0.6f}};                   // voxel (3,2,0)
  c.intensity = {1, 2, 6, 10, 4, 8};
  const PointCloud d = VoxelDownsample(c, 1.0);
  ASSERT_EQ(d.size(), 3u);
  ASSERT_TRUE(d.has_intensity());
  // Output is ordered by voxel, x-major.
  EXPECT_NEAR(d.xyz[0].x(), 0.2f, 1e-6);
  EXPECT_NEAR(d.xyz[0].y(), 0.3f, 1e-6);
  EXPECT_NEAR(d.xyz[0].z(), 0.4f, 1e-6);
  EXPECT_NEAR(d.intensity[0], 3.0f, 1e-6);
  EXPECT_EQ(d.xyz[1], Eigen::Vector3f(1.5f, 0.5f, 0.5f));
  EXPECT_EQ(d.intensity[1], 10.0f);
  EXPECT_NEAR(d.xyz[2].x(), 3.5f, 1e-6);
  EXPECT_NEAR(d.xyz[2].y(), 2.5f, 1e-6);
  EXPECT_NEAR(d.xyz[2].z(), 0.3f, 1e-6);
  EXPECT_NEAR(d.intensity[2], 6.0f, 1e-6);
}

TEST(VoxelDownsample, OnePointPerOccupiedVoxel) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<float> u(0.0f, 10.0f);
  PointCloud c;
  for (int i = 0; i < 100000; ++i) c.xyz.emplace_back(u(rng), u(rng), u(rng));
  c.xyz.emplace_back(NAN, 0.0f, 0.0f);
  const double voxel = 0.5;
  const PointCloud d = VoxelDownsample(c, voxel);
  EXPECT_FALSE(d.has_intensity());
  // 20^3 voxels, each with about 12.5 points: all occupied.
  EXPECT_EQ(d.size(), 8000u);
  // Every output point is the mean of its voxel, so it stays inside it and voxels differ.
  std::vector<int64_t> keys;
  for (const auto& p : d.xyz) {
    const Eigen::Vector3f q = p / voxel;
    keys.push_back(static_cast<int64_t>(std::floor(q.x())) * 1000000 +
                   static_cast<int64_t>(std::floor(q.y())) * 1000 + static_cast<int64_t>(std::floor(q.z())));
  }
  std::sort(keys.begin(), keys.end());
  EXPECT_EQ(std::unique(keys.begin(), keys.end()), keys.end());
}

TEST(VoxelDownsample, RejectsNonPositiveVoxel) {
  PointCloud c;
  c.xyz = {{0, 0, 0}};
  EXPECT_THROW(VoxelDownsample(c, 0.0), CheckError);
  EXPECT_THROW(VoxelDownsample(c, -1.0), CheckError);
  EXPECT_THROW(VoxelDownsample(c, NAN), CheckError);
  EXPECT_TRUE(VoxelDownsample(PointCloud{}, 1.0).empty());
}

}  // namespace
}  // namespace camloc::map
