#include "core/geometry/trajectory.h"

#include <gtest/gtest.h>

#include "tests/testing/testing.h"

namespace camloc {
namespace {

TEST(TrajectoryTest, InterpolatesAtTimestamp) {
  Trajectory t;
  t.Add(10.0, Pose::FromRollPitchYaw(0, 0, 0, Eigen::Vector3d(0, 0, 0)));
  t.Add(12.0, Pose::FromRollPitchYaw(0, 0, 1.0, Eigen::Vector3d(2, 4, 0)));
  ASSERT_TRUE(t.Check().ok());
  auto mid = t.At(11.0);
  ASSERT_TRUE(mid.ok()) << mid.message();
  EXPECT_TRUE(mid->translation().isApprox(Eigen::Vector3d(1, 2, 0)));
  EXPECT_NEAR(RollPitchYawFromQuaternion(mid->rotation())[2], 0.5, 1e-12);
  EXPECT_THAT(*t.At(10.0), testing::PoseNear(t.poses[0], 1e-9, 1e-12));
  EXPECT_THAT(*t.At(12.0), testing::PoseNear(t.poses[1], 1e-9, 1e-12));
  EXPECT_FALSE(t.At(9.99).ok());
  EXPECT_FALSE(t.At(12.01).ok());
  EXPECT_NEAR(t.PathLength(), std::sqrt(20.0), 1e-12);
  EXPECT_DOUBLE_EQ(t.Duration(), 2.0);
}

TEST(TrajectoryTest, CheckFindsNonIncreasingStamps) {
  Trajectory t;
  t.Add(1, Pose());
  t.Add(1, Pose());
  EXPECT_FALSE(t.Check().ok());
  EXPECT_NE(t.Check().message().find("pose 1"), std::string::npos);
}

}  // namespace
}  // namespace camloc
