#include "core/geometry/perturb.h"

#include <gtest/gtest.h>

#include "tests/testing/testing.h"

namespace camloc {
namespace {

TEST(PerturbTest, SameSeedSameSamples) {
  PoseSampler a(42), b(42), c(43);
  const auto range = PerturbationRange::Paper();
  bool any_differs = false;
  for (int i = 0; i < 100; ++i) {
    const Pose pa = a.SampleDelta(range), pb = b.SampleDelta(range), pc = c.SampleDelta(range);
    EXPECT_EQ(pa.translation(), pb.translation());
    EXPECT_EQ(pa.rotation().coeffs(), pb.rotation().coeffs());
    any_differs |= (pa.translation() - pc.translation()).norm() > 1e-9;
  }
  EXPECT_TRUE(any_differs);
}

TEST(PerturbTest, SamplesStayInRangeAndFillIt) {
  PoseSampler s(7);
  const auto range = PerturbationRange::Paper();
  Eigen::Vector3d tmin = Eigen::Vector3d::Constant(1e9), tmax = -tmin, rmin = tmin, rmax = -tmin;
  for (int i = 0; i < 5000; ++i) {
    const Pose d = s.SampleDelta(range);
    const Eigen::Vector3d rpy = RollPitchYawFromQuaternion(d.rotation()) * (180 / M_PI);
    tmin = tmin.cwiseMin(d.translation());
    tmax = tmax.cwiseMax(d.translation());
    rmin = rmin.cwiseMin(rpy);
    rmax = rmax.cwiseMax(rpy);
  }
  for (int k = 0; k < 3; ++k) {
    EXPECT_GE(tmin[k], -0.5);
    EXPECT_LE(tmax[k], 0.5);
    EXPECT_LT(tmin[k], -0.49);
    EXPECT_GT(tmax[k], 0.49);
    EXPECT_GE(rmin[k], -5 - 1e-9);
    EXPECT_LE(rmax[k], 5 + 1e-9);
    EXPECT_LT(rmin[k], -4.9);
    EXPECT_GT(rmax[k], 4.9);
  }
}

TEST(PerturbTest, CmrnetPresetIsAsymmetricInZ) {
  const auto r = PerturbationRange::Cmrnet();
  EXPECT_EQ(r.trans_min_m.z(), -2.0);
  EXPECT_EQ(r.trans_max_m.z(), 1.0);
  EXPECT_EQ(r.trans_max_m.x(), 2.0);
  EXPECT_EQ(r.rot_max_deg.y(), 10.0);
  PoseSampler s(1);
  for (int i = 0; i < 2000; ++i) {
    const double z = s.SampleDelta(r).translation().z();
    EXPECT_GE(z, -2.0);
    EXPECT_LE(z, 1.0);
  }
}

TEST(PerturbTest, PerturbAppliesDeltaInThePoseFrame) {
  const Pose world_from_cam = Pose::FromRollPitchYaw(0, 0, M_PI / 2, Eigen::Vector3d(10, 0, 0));
  PoseSampler s(3);
  PoseSampler s2(3);
  const Pose guess = s.Perturb(world_from_cam, PerturbationRange::Paper());
  const Pose delta = s2.SampleDelta(PerturbationRange::Paper());
  // The label P_d^-1 * P_i is the inverse of the drawn delta.
  EXPECT_THAT(guess.Inverse() * world_from_cam, testing::PoseNear(delta.Inverse(), 1e-9, 1e-12));
}

TEST(PerturbTest, CheckRejectsInvertedRange) {
  PerturbationRange r = PerturbationRange::Paper();
  EXPECT_TRUE(r.Check().ok());
  r.trans_min_m.y() = 1.0;
  EXPECT_FALSE(r.Check().ok());
}

}  // namespace
}  // namespace camloc
