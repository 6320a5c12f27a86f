#include "core/map/manhattan_axes.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

namespace camloc::map {
namespace {

constexpr double kDeg = M_PI / 180.0;

// Points on a rectangle of the plane through `origin` spanned by u and v (metres),
// `spacing` apart, with Gaussian noise along the normal.
void AddPlane(PointCloud* c, const Eigen::Vector3d& origin, const Eigen::Vector3d& u, double lu,
              const Eigen::Vector3d& v, double lv, std::mt19937_64* rng, double spacing = 0.05, double noise = 0.01) {
  std::normal_distribution<double> n(0, noise);
  const Eigen::Vector3d normal = u.cross(v).normalized();
  for (double a = 0; a <= lu; a += spacing)
    for (double b = 0; b <= lv; b += spacing)
      c->xyz.push_back((origin + a * u + b * v + n(*rng) * normal).cast<float>());
}

// A hall 30 m x 20 m x 3 m with a floor, a ceiling, four walls and a row of square pillars,
// built along x and y; then turned by `yaw` about z and by `tilt` about x.
PointCloud Hall(double yaw, double tilt = 0, uint64_t seed = 1) {
  std::mt19937_64 rng(seed);
  PointCloud c;
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY(), z = Eigen::Vector3d::UnitZ();
  AddPlane(&c, {0, 0, 0}, x, 30, y, 20, &rng, 0.1);
  AddPlane(&c, {0, 0, 3}, x, 30, y, 20, &rng, 0.1);
  AddPlane(&c, {0, 0, 0}, x, 30, z, 3, &rng);
  AddPlane(&c, {0, 20, 0}, x, 30, z, 3, &rng);
  AddPlane(&c, {0, 0, 0}, y, 20, z, 3, &rng);
  AddPlane(&c, {30, 0, 0}, y, 20, z, 3, &rng);
  for (double px = 5; px < 30; px += 8) {
    AddPlane(&c, {px, 10, 0}, x, 0.6, z, 3, &rng);
    AddPlane(&c, {px, 10.6, 0}, x, 0.6, z, 3, &rng);
    AddPlane(&c, {px, 10, 0}, y, 0.6, z, 3, &rng);
    AddPlane(&c, {px + 0.6, 10, 0}, y, 0.6, z, 3, &rng);
  }
  const Eigen::Matrix3d r = (Eigen::AngleAxisd(tilt, x) * Eigen::AngleAxisd(yaw, z)).toRotationMatrix();
  for (auto& p : c.xyz) p = (r * p.cast<double>()).cast<float>();
  return c;
}

TEST(EstimateManhattanAxes, FindsTheTurnOfAHall) {
  for (const double yaw_deg : {0.0, 7.5, 20.0, -33.0}) {
    SCOPED_TRACE(yaw_deg);
    const auto axes = EstimateManhattanAxes(Hall(yaw_deg * kDeg));
    ASSERT_TRUE(axes.ok()) << axes.message();
    EXPECT_NEAR(axes->yaw_rad / kDeg, yaw_deg, 0.1);
    EXPECT_LT(axes->tilt_deg, 0.1);
    EXPECT_GT(axes->wall_patches, 100);
    EXPECT_GT(axes->floor_patches, 1000);
    EXPECT_GT(axes->inlier_share, 0.95);
  }
}

TEST(EstimateManhattanAxes, TurnsAreTakenModuloNinetyDegrees) {
  // 50 deg and -40 deg are the same axes; the answer lies in [-45, 45).
  const auto axes = EstimateManhattanAxes(Hall(50 * kDeg));
  ASSERT_TRUE(axes.ok()) << axes.message();
  EXPECT_NEAR(axes->yaw_rad / kDeg, -40, 0.1);
  const auto near_edge = EstimateManhattanAxes(Hall(44.5 * kDeg));
  ASSERT_TRUE(near_edge.ok()) << near_edge.message();
  EXPECT_NEAR(near_edge->yaw_rad / kDeg, 44.5, 0.1);
}

TEST(EstimateManhattanAxes, ClutterOffTheAxesDoesNotMoveTheEstimate) {
  PointCloud c = Hall(12 * kDeg);
  // A few walls at other angles (less area than the hall's own), some of them only 3 deg
  // off the hall's axes, as the sides of cars parked a little askew are.
  std::mt19937_64 rng(5);
  for (const double a : {31.0, 48.0, 70.0, 15.0, 15.0, 105.0}) {
    const Eigen::Vector3d u(std::cos(a * kDeg), std::sin(a * kDeg), 0);
    AddPlane(&c, {10, 5, 0}, u, 4, Eigen::Vector3d::UnitZ(), 3, &rng);
  }
  const auto axes = EstimateManhattanAxes(c);
  ASSERT_TRUE(axes.ok()) << axes.message();
  EXPECT_NEAR(axes->yaw_rad / kDeg, 12, 0.1);
  EXPECT_LT(axes->inlier_share, 0.97);
}

TEST(EstimateManhattanAxes, RefusesATiltedMap) {
  const auto axes = EstimateManhattanAxes(Hall(10 * kDeg, 3 * kDeg));
  ASSERT_FALSE(axes.ok());
  EXPECT_NE(axes.message().find("tilted 3"), std::string::npos) << axes.message();
  EXPECT_NE(axes.message().find("z axis is not up"), std::string::npos);
  // Within the allowed tilt it answers.
  EXPECT_TRUE(EstimateManhattanAxes(Hall(10 * kDeg, 0.5 * kDeg)).ok());
}

TEST(EstimateManhattanAxes, RefusesARoundRoom) {
  // Walls facing every direction: no pair of axes holds much of them.
  std::mt19937_64 rng(2);
  PointCloud c;
  for (int k = 0; k < 72; ++k) {
    const double a = k * 5.0 * kDeg;
    const Eigen::Vector3d p(10 * std::cos(a), 10 * std::sin(a), 0);
    const Eigen::Vector3d t(-std::sin(a), std::cos(a), 0);
    AddPlane(&c, p, t, 0.87, Eigen::Vector3d::UnitZ(), 3, &rng);
  }
  const auto axes = EstimateManhattanAxes(c);
  ASSERT_FALSE(axes.ok());
  EXPECT_NE(axes.message().find("not built along two orthogonal horizontal directions"), std::string::npos)
      << axes.message();
}

TEST(EstimateManhattanAxes, RefusesAMapWithoutWalls) {
  std::mt19937_64 rng(3);
  PointCloud floor_only;
  AddPlane(&floor_only, {0, 0, 0}, Eigen::Vector3d::UnitX(), 20, Eigen::Vector3d::UnitY(), 20, &rng, 0.1);
  const auto axes = EstimateManhattanAxes(floor_only);
  ASSERT_FALSE(axes.ok());
  EXPECT_NE(axes.message().find("too few walls"), std::string::npos) << axes.message();
  EXPECT_FALSE(EstimateManhattanAxes(PointCloud{}).ok());
}

TEST(EstimateManhattanAxes, NonFinitePointsAreIgnored) {
  PointCloud c = Hall(15 * kDeg);
  c.xyz.insert(c.xyz.begin() + 100, Eigen::Vector3f(std::nanf(""), 0, 0));
  c.xyz.push_back(Eigen::Vector3f(1, std::numeric_limits<float>::infinity(), 0));
  const auto axes = EstimateManhattanAxes(c);
  ASSERT_TRUE(axes.ok()) << axes.message();
  EXPECT_NEAR(axes->yaw_rad / kDeg, 15, 0.1);
}

TEST(EstimateManhattanAxes, ThinsALargeMapWithoutPickingOutAPattern) {
  // The hall's points interleaved with as many scattered far above it (too sparse to form
  // a patch): a stride of 2 would keep only the scatter (or only the hall).
  const PointCloud hall = Hall(12 * kDeg);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<float> far(-500, 500);
  PointCloud c;
  for (const auto& p : hall.xyz) {
    c.xyz.emplace_back(far(rng), far(rng), 100.0f + far(rng) / 50);
    c.xyz.push_back(p);
  }
  const auto full = EstimateManhattanAxes(c);  // under the default cap: every point
  ASSERT_TRUE(full.ok()) << full.message();
  EXPECT_EQ(full->points_used, c.size());
  ManhattanAxesOptions o;
  o.max_points = c.size() / 2;
  const auto thinned = EstimateManhattanAxes(c, o);
  ASSERT_TRUE(thinned.ok()) << thinned.message();
  EXPECT_NEAR(static_cast<double>(thinned->points_used), static_cast<double>(o.max_points), 0.02 * o.max_points);
  EXPECT_NEAR(thinned->yaw_rad / kDeg, 12.0, 0.1);
  EXPECT_NEAR(thinned->yaw_rad / kDeg, full->yaw_rad / kDeg, 0.05);
  EXPECT_GT(thinned->wall_patches, full->wall_patches / 2);
  // A quarter is still enough for this hall; the same call is repeatable.
  o.max_points = c.size() / 8;
  const auto quarter = EstimateManhattanAxes(c, o);
  ASSERT_TRUE(quarter.ok()) << quarter.message();
  EXPECT_NEAR(quarter->yaw_rad / kDeg, 12.0, 0.1);
  EXPECT_EQ(EstimateManhattanAxes(c, o)->yaw_rad, quarter->yaw_rad);
}

TEST(EstimateManhattanAxes, RejectsBadOptions) {
  const PointCloud c = Hall(0);
  const auto bad = [&c](auto edit) {
    ManhattanAxesOptions o;
    edit(o);
    return EstimateManhattanAxes(c, o);
  };
  EXPECT_FALSE(bad([](ManhattanAxesOptions& o) { o.patch_m = 0; }).ok());
  EXPECT_FALSE(bad([](ManhattanAxesOptions& o) { o.min_patch_points = 2; }).ok());
  EXPECT_FALSE(bad([](ManhattanAxesOptions& o) { o.max_flatness = 1; }).ok());
  EXPECT_FALSE(bad([](ManhattanAxesOptions& o) { o.class_tolerance_deg = 50; }).ok());
  EXPECT_FALSE(bad([](ManhattanAxesOptions& o) { o.inlier_deg = std::nan(""); }).ok());
  EXPECT_FALSE(bad([](ManhattanAxesOptions& o) { o.min_inlier_share = 1.5; }).ok());
  EXPECT_FALSE(bad([](ManhattanAxesOptions& o) { o.max_tilt_deg = 0; }).ok());
}

}  // namespace
}  // namespace camloc::map
