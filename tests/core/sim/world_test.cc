#include "core/sim/world.h"

#include <gtest/gtest.h>

#include "core/sim/paths.h"
#include "core/sim/ray_scene.h"

namespace camloc::sim {
namespace {

TEST(GarageTest, TinyGarageHasTheExpectedParts) {
  auto g = BuildGarage(GarageOptions::Tiny(), 3);
  ASSERT_TRUE(g.ok()) << g.message();
  const Garage& garage = **g;
  EXPECT_GE(garage.spacing_x_m, 7.5);
  EXPECT_LE(garage.spacing_x_m, 8.5);
  EXPECT_EQ(garage.cells_y % 2, 1);  // bays, aisle, ..., bays
  EXPECT_FALSE(garage.bays.empty());
  EXPECT_FALSE(garage.lights.empty());
  EXPECT_FALSE(garage.signs.empty());
  EXPECT_GE(garage.cross_x.size(), 2u);
  EXPECT_GE(garage.aisle_y.size(), 1u);
  int per_material[static_cast<int>(Material::kCount)] = {0};
  for (Material m : garage.structure.material) ++per_material[static_cast<int>(m)];
  for (Material m : {Material::kFloor, Material::kWall, Material::kCeiling, Material::kPillar, Material::kBeam,
                     Material::kPipe, Material::kLightFixture, Material::kPaintWhite, Material::kSignNumber,
                     Material::kSignExit, Material::kRamp})
    EXPECT_GT(per_material[static_cast<int>(m)], 0) << MaterialName(m);
  // The floor is the garage's footprint.
  EXPECT_GT(garage.structure.SurfaceArea(), 2 * garage.width_m * garage.depth_m);
}

TEST(GarageTest, SameSeedSameGarageOtherSeedOtherGarage) {
  auto a = BuildGarage(GarageOptions::Demo(), 11), b = BuildGarage(GarageOptions::Demo(), 11),
       c = BuildGarage(GarageOptions::Demo(), 12);
  ASSERT_TRUE(a.ok() && b.ok() && c.ok());
  ASSERT_EQ((*a)->structure.vertices.size(), (*b)->structure.vertices.size());
  EXPECT_TRUE((*a)->structure.vertices == (*b)->structure.vertices);
  EXPECT_FALSE((*a)->structure.vertices.size() == (*c)->structure.vertices.size() &&
               (*a)->structure.vertices == (*c)->structure.vertices);
}

TEST(GarageTest, BadOptionsAreRejectedWithTheField) {
  GarageOptions o = GarageOptions::Tiny();
  o.min_width_m = -5;
  auto g = BuildGarage(o, 1);
  ASSERT_FALSE(g.ok());
  EXPECT_NE(g.message().find("width"), std::string::npos) << g.message();
  o = GarageOptions::Tiny();
  o.occupancy = 1.5;
  EXPECT_NE(BuildGarage(o, 1).message().find("occupancy"), std::string::npos);
}

TEST(WorldTest, CollectionTimesChangeCarsAndLights) {
  auto g = BuildGarage(GarageOptions::Demo(), 5);
  ASSERT_TRUE(g.ok());
  const World w0 = BuildWorld(*g, MakeCollectionTime(**g, 0));
  const World w1 = BuildWorld(*g, MakeCollectionTime(**g, 1));
  const World w0b = BuildWorld(*g, MakeCollectionTime(**g, 0));
  EXPECT_FALSE(w0.cars.empty());
  EXPECT_EQ(w0.cars.size(), w0b.cars.size());
  EXPECT_TRUE(w0.mesh.vertices == w0b.mesh.vertices);
  EXPECT_FALSE(w0.mesh.vertices == w1.mesh.vertices);  // cars added, removed or moved
  // At the survey time every fixture is on; later some are off.
  EXPECT_EQ(std::count(w0.light_on.begin(), w0.light_on.end(), 1), static_cast<long>(w0.light_on.size()));
  EXPECT_LT(std::count(w1.light_on.begin(), w1.light_on.end(), 1), static_cast<long>(w1.light_on.size()));
}

TEST(PathsTest, TrajectoryIsSmoothInsideTheGarageAndKeyframesAreOneToTwoMetresApart) {
  auto g = BuildGarage(GarageOptions::Demo(), 9);
  ASSERT_TRUE(g.ok());
  auto t = MakeVehicleTrajectory(**g, 0, 0, 60, TrajectoryOptions());
  ASSERT_TRUE(t.ok()) << t.message();
  ASSERT_EQ(t->size(), 60u);
  for (size_t i = 1; i < t->size(); ++i) {
    const double d = (t->poses[i].translation() - t->poses[i - 1].translation()).norm();
    EXPECT_GT(d, 0.8) << i;  // chord of a 1-2 m arc
    EXPECT_LT(d, 2.05) << i;
    const double turn = RadToDeg(RotationAngle(t->poses[i - 1].rotation().inverse() * t->poses[i].rotation()));
    EXPECT_LT(turn, 45.0) << i;
  }
  for (const auto& p : t->poses) {
    EXPECT_GT(p.translation().x(), 1.0);
    EXPECT_LT(p.translation().x(), (*g)->width_m - 1.0);
    EXPECT_GT(p.translation().y(), 1.0);
    EXPECT_LT(p.translation().y(), (*g)->depth_m - 1.0);
  }
  // Another trajectory index is another route; another time re-drives the same one.
  auto other = MakeVehicleTrajectory(**g, 1, 0, 60, TrajectoryOptions());
  auto again = MakeVehicleTrajectory(**g, 0, 1, 60, TrajectoryOptions());
  ASSERT_TRUE(other.ok() && again.ok());
  double diff_other = 0, diff_again = 0;
  for (size_t i = 0; i < 60; ++i) {
    diff_other += (other->poses[i].translation() - t->poses[i].translation()).norm() / 60;
    diff_again += (again->poses[i].translation() - t->poses[i].translation()).norm() / 60;
  }
  EXPECT_GT(diff_other, 2.0);
  EXPECT_LT(diff_again, 0.5);
  EXPECT_FALSE(MakeVehicleTrajectory(**g, 0, 0, 0, TrajectoryOptions()).ok());
}

TEST(RaySceneTest, HitsTheFloorStraightDown) {
  auto g = BuildGarage(GarageOptions::Tiny(), 3);
  ASSERT_TRUE(g.ok());
  auto scene = RayScene::Build((*g)->structure);
  ASSERT_TRUE(scene.ok()) << scene.message();
  const Eigen::Vector3f o(4.0f, 12.0f + 0.37f, 1.5f);
  const RayHit h = (*scene)->IntersectOne(o, Eigen::Vector3f(0, 0, -1), 100.0f);
  ASSERT_TRUE(h.hit());
  EXPECT_NEAR(h.t, 1.5f - 0.004f * ((*g)->structure.material[h.triangle] != Material::kFloor), 1e-4);
  RayHit packet[3];
  const Eigen::Vector3f os[3] = {o, o, o};
  const Eigen::Vector3f ds[3] = {{0, 0, -1}, {0, 0, 1}, {0, 0, -1}};
  (*scene)->Intersect(os, ds, 3, 0.0f, 100.0f, packet);
  EXPECT_NEAR(packet[0].t, h.t, 1e-5);
  // Up: the ceiling, or a beam, pipe or fixture hanging at most 0.9 m below it.
  EXPECT_LE(packet[1].t, (*g)->height_m - 1.5 + 1e-3);
  EXPECT_GE(packet[1].t, (*g)->height_m - 1.5 - 0.9);
  float tmax[2] = {1.0f, 2.0f};
  uint8_t occ[2];
  (*scene)->Occluded(os, ds, tmax, 2, 0.0f, occ);
  EXPECT_EQ(occ[0], 0);  // floor farther than 1 m
  EXPECT_EQ(occ[1], 1);  // the ceiling is at most 1.7 m above
  EXPECT_FALSE(RayScene::Build(TriangleMesh()).ok());
}

}  // namespace
}  // namespace camloc::sim
