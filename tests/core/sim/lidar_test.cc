#include "core/sim/lidar.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/map/voxel_filter.h"
#include "core/sim/ray_scene.h"

namespace camloc::sim {
namespace {

// Distance from p to triangle abc (Ericson, Real-Time Collision Detection 5.1.5).
double PointTriangleDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                             const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return (p - a).norm();
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return (p - b).norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + ab * (d1 / (d1 - d3)))).norm();
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return (p - c).norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + ac * (d2 / (d2 - d6)))).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return (p - (b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))))).norm();
  const double denom = 1.0 / (va + vb + vc);
  return (p - (a + ab * (vb * denom) + ac * (vc * denom))).norm();
}

class LidarTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto g = BuildGarage(GarageOptions::Tiny(), 21);
    ASSERT_TRUE(g.ok()) << g.message();
    world_ = BuildWorld(*g, MakeCollectionTime(**g, 0));
    auto s = RayScene::Build(world_.mesh);
    ASSERT_TRUE(s.ok()) << s.message();
    scene_ = *s;
    options_.scan_spacing_m = 4.0;
    options_.pose_noise_m = 0;
    options_.pose_noise_deg = 0;
    options_.seed = 5;
  }
  World world_;
  std::shared_ptr<RayScene> scene_;
  SurveyOptions options_;
};

TEST_F(LidarTest, PointsLieOnSurfacesWithinTheRangeNoise) {
  options_.voxel_m = 0;  // raw returns
  auto r = RunSurvey(world_, *scene_, options_);
  ASSERT_TRUE(r.ok()) << r.message();
  ASSERT_GT(r->map.size(), 1000u);
  const auto& m = world_.mesh;
  int within = 0, n = 0;
  for (size_t i = 0; i < r->map.size(); i += r->map.size() / 300) {
    const Eigen::Vector3d p = r->map.xyz[i].cast<double>();
    double best = 1e9;
    for (const auto& t : m.triangles)
      best = std::min(best, PointTriangleDistance(p, m.vertices[t[0]].cast<double>(), m.vertices[t[1]].cast<double>(),
                                                  m.vertices[t[2]].cast<double>()));
    ++n;
    // Range noise is 3 cm along the ray; the distance to the surface is at most that.
    within += best < 4 * options_.lidar.range_noise_m;
    EXPECT_LT(best, 6 * options_.lidar.range_noise_m) << "point " << p.transpose();
  }
  EXPECT_GT(within, 0.99 * n);
  for (float v : r->map.intensity) {
    ASSERT_GE(v, 1.0f);
    ASSERT_LE(v, 255.0f);
  }
}

TEST_F(LidarTest, SixteenBeamsAndTheRangeLimit) {
  LidarOptions lo;
  std::vector<ScanPoint> pts;
  const Pose p = Pose(Eigen::Quaterniond::Identity(), Eigen::Vector3d(world_.garage->cross_x[0], world_.garage->aisle_y[0], 1.8));
  SimulateScan(world_, *scene_, lo, p, p, 1, &pts);
  ASSERT_GT(pts.size(), 0.5 * lo.firings() * lo.beams);  // indoors almost every ray returns
  EXPECT_LE(pts.size(), static_cast<size_t>(lo.firings() * lo.beams));
  // Elevation angles of the returns cluster on 16 beams, 2 degrees apart.
  std::vector<int> per_beam(16, 0);
  for (const auto& sp : pts) {
    const Eigen::Vector3d d = (sp.world.cast<double>() - p.translation());
    const double el = RadToDeg(std::asin(d.z() / d.norm()));
    const int b = static_cast<int>(std::lround((el + 15) / 2));
    ASSERT_GE(b, 0);
    ASSERT_LT(b, 16);
    EXPECT_LT(std::abs(el - (-15 + 2 * b)), 0.2);  // noise moves points along the ray only
    ++per_beam[b];
  }
  for (int c : per_beam) EXPECT_GT(c, 0);
  lo.max_range_m = 3.0;
  SimulateScan(world_, *scene_, lo, p, p, 1, &pts);
  for (const auto& sp : pts) EXPECT_LE(sp.range_m, 3.0f);
}

TEST_F(LidarTest, MapIsTheVoxelFilterOfTheScansAndSparseLikeA16LineSurvey) {
  options_.voxel_m = 0;
  auto raw = RunSurvey(world_, *scene_, options_);
  options_.voxel_m = 0.1;
  auto map = RunSurvey(world_, *scene_, options_);
  ASSERT_TRUE(raw.ok() && map.ok());
  // The streaming accumulation equals camloc::map::VoxelDownsample of all the scans.
  const PointCloud ref = map::VoxelDownsample(raw->map, 0.1);
  ASSERT_EQ(ref.size(), map->map.size());
  for (size_t i = 0; i < ref.size(); i += 97) EXPECT_LT((ref.xyz[i] - map->map.xyz[i]).norm(), 1e-4);

  // Sparseness on the walls: a dense sampling of a wall at 0.1 m would fill every voxel of
  // its face (100 per m^2). Sixteen beams hit a wall at 16 heights from each position, so
  // from a few scan positions only a fraction of the face voxels is filled.
  const Garage& g = *world_.garage;
  int wall_points = 0;
  for (const auto& p : map->map.xyz)
    if (p.y() < 0.05f && p.z() > 0.2f && p.z() < g.height_m - 0.2f) ++wall_points;  // the south wall
  const double wall_area = g.width_m * (g.height_m - 0.4);
  const double density = wall_points / wall_area;  // points per m^2
  EXPECT_GT(density, 1.0);
  EXPECT_LT(density, 0.6 * 100.0);
  // And points per m^2 of all surfaces stays far below a dense sampling.
  const double all_density = map->map.size() / world_.mesh.SurfaceArea();
  EXPECT_LT(all_density, 0.5 * 100.0);
  EXPECT_GT(all_density, 0.5);
}

TEST_F(LidarTest, SameSeedSameMap) {
  auto a = RunSurvey(world_, *scene_, options_);
  options_.threads = 1;
  auto b = RunSurvey(world_, *scene_, options_);
  ASSERT_TRUE(a.ok() && b.ok());
  ASSERT_EQ(a->map.size(), b->map.size());
  EXPECT_TRUE(a->map.xyz == b->map.xyz);
  EXPECT_TRUE(a->map.intensity == b->map.intensity);
}

TEST_F(LidarTest, BadOptionsAreRejected) {
  options_.lidar.beams = 0;
  auto r = RunSurvey(world_, *scene_, options_);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("beams"), std::string::npos);
  options_.lidar.beams = 16;
  options_.scan_spacing_m = -1;
  EXPECT_NE(RunSurvey(world_, *scene_, options_).message().find("scan spacing"), std::string::npos);
}

}  // namespace
}  // namespace camloc::sim
