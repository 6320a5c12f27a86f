#include "core/geometry/pose.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "tests/testing/testing.h"

namespace camloc {
namespace {

using testing::PoseNear;
using testing::RandomPose;

constexpr int kTrials = 500;

TEST(PoseTest, DefaultIsIdentity) {
  const Pose p;
  EXPECT_TRUE(p.Matrix().isApprox(Eigen::Matrix4d::Identity()));
  const Eigen::Vector3d v(1, 2, 3);
  EXPECT_TRUE((p * v).isApprox(v));
}

TEST(PoseTest, CompositionMatchesMatrices) {
  std::mt19937_64 rng(1);
  for (int i = 0; i < kTrials; ++i) {
    const Pose a_from_b = RandomPose(rng), b_from_c = RandomPose(rng);
    const Eigen::Matrix4d m = a_from_b.Matrix() * b_from_c.Matrix();
    EXPECT_TRUE((a_from_b * b_from_c).Matrix().isApprox(m, 1e-10));
    const Eigen::Vector3d p(0.3, -2, 5);
    EXPECT_TRUE(((a_from_b * b_from_c) * p).isApprox(a_from_b * (b_from_c * p), 1e-10));
  }
}

TEST(PoseTest, ComposeWithInverseIsIdentity) {
  std::mt19937_64 rng(2);
  for (int i = 0; i < kTrials; ++i) {
    const Pose p = RandomPose(rng, 100.0);
    EXPECT_THAT(p * p.Inverse(), PoseNear(Pose(), 1e-9, 1e-9));
    EXPECT_THAT(p.Inverse() * p, PoseNear(Pose(), 1e-9, 1e-9));
    EXPECT_TRUE(p.Inverse().Matrix().isApprox(p.Matrix().inverse(), 1e-9));
  }
}

TEST(PoseTest, ExpLogSO3RoundTrip) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < kTrials; ++i) {
    Eigen::Vector3d axis(u(rng), u(rng), u(rng));
    axis.normalize();
    const double angle = std::abs(u(rng)) * (M_PI - 1e-6);
    const Eigen::Vector3d w = axis * angle;
    EXPECT_TRUE(LogSO3(ExpSO3(w)).isApprox(w, 1e-9)) << w.transpose();
    // Against Eigen's AngleAxis.
    EXPECT_TRUE(ExpSO3(w).isApprox(Eigen::AngleAxisd(angle, axis).toRotationMatrix(), 1e-12));
  }
  // Tiny angles.
  const Eigen::Vector3d tiny(1e-14, -2e-14, 3e-14);
  EXPECT_TRUE(LogSO3(ExpSO3(tiny)).isApprox(tiny, 1e-6));
  EXPECT_NEAR(LogSO3(Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-15);
}

TEST(PoseTest, ExpLogSE3RoundTrip) {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < kTrials; ++i) {
    Vector6d xi;
    for (int k = 0; k < 3; ++k) xi[k] = 5 * u(rng);
    for (int k = 3; k < 6; ++k) xi[k] = 1.7 * u(rng);
    EXPECT_TRUE(LogSE3(ExpSE3(xi)).isApprox(xi, 1e-9)) << xi.transpose();
    const Pose T = RandomPose(rng);
    EXPECT_THAT(ExpSE3(LogSE3(T)), PoseNear(T, 1e-7, 1e-9));
  }
}

TEST(PoseTest, ExpSE3MatchesMatrixExponential) {
  // exp([w]x, rho) with a pure rotation about z by 90 deg and rho along x: the screw motion
  // ends at t = J(phi) rho. For phi = (0,0,pi/2), rho = (1,0,0): t = (2/pi, 2/pi, 0).
  Vector6d xi;
  xi << 1, 0, 0, 0, 0, M_PI / 2;
  const Pose T = ExpSE3(xi);
  EXPECT_NEAR(T.translation().x(), 2 / M_PI, 1e-12);
  EXPECT_NEAR(T.translation().y(), 2 / M_PI, 1e-12);
  EXPECT_NEAR(T.translation().z(), 0, 1e-12);
}

TEST(PoseTest, RollPitchYawRoundTrips) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < kTrials; ++i) {
    const double roll = u(rng) * M_PI * 0.999, pitch = u(rng) * M_PI / 2 * 0.999,
                 yaw = u(rng) * M_PI * 0.999;
    const Eigen::Quaterniond q = QuaternionFromRollPitchYaw(roll, pitch, yaw);
    const Eigen::Vector3d rpy = RollPitchYawFromQuaternion(q);
    EXPECT_NEAR(rpy[0], roll, 1e-9);
    EXPECT_NEAR(rpy[1], pitch, 1e-9);
    EXPECT_NEAR(rpy[2], yaw, 1e-9);
    // Quaternion -> rotation vector -> quaternion.
    const Eigen::Quaterniond q2 = QuaternionFromRotationVector(RotationVectorFromQuaternion(q));
    EXPECT_NEAR(std::abs(q.dot(q2)), 1.0, 1e-12);
    // Rotation vector -> rpy agrees with the quaternion path.
    EXPECT_TRUE(RollPitchYawFromRotationVector(RotationVectorFromQuaternion(q)).isApprox(rpy, 1e-9));
  }
}

TEST(PoseTest, RollPitchYawConventionIsZYX) {
  // A yaw of 90 deg turns x into y; a pitch of 90 deg turns z into x; a roll of 90 deg
  // turns y into z.
  EXPECT_TRUE((QuaternionFromRollPitchYaw(0, 0, M_PI / 2) * Eigen::Vector3d::UnitX())
                  .isApprox(Eigen::Vector3d::UnitY(), 1e-12));
  EXPECT_TRUE((QuaternionFromRollPitchYaw(0, M_PI / 2, 0) * Eigen::Vector3d::UnitZ())
                  .isApprox(Eigen::Vector3d::UnitX(), 1e-12));
  EXPECT_TRUE((QuaternionFromRollPitchYaw(M_PI / 2, 0, 0) * Eigen::Vector3d::UnitY())
                  .isApprox(Eigen::Vector3d::UnitZ(), 1e-12));
  // Gimbal lock keeps the rotation.
  const Eigen::Quaterniond q = QuaternionFromRollPitchYaw(0.3, M_PI / 2, 0.2);
  const Eigen::Vector3d rpy = RollPitchYawFromQuaternion(q);
  EXPECT_NEAR(std::abs(q.dot(QuaternionFromRollPitchYaw(rpy[0], rpy[1], rpy[2]))), 1.0, 1e-9);
}

TEST(PoseTest, InterpolationEndPointsAndMidpoint) {
  std::mt19937_64 rng(6);
  for (int i = 0; i < kTrials; ++i) {
    const Pose a = RandomPose(rng), b = RandomPose(rng);
    EXPECT_THAT(Interpolate(a, b, 0.0), PoseNear(a, 1e-7, 1e-12));
    EXPECT_THAT(Interpolate(a, b, 1.0), PoseNear(b, 1e-7, 1e-12));
    // The midpoint rotation is half-way along the geodesic.
    const Pose m = Interpolate(a, b, 0.5);
    const double d_am = RotationAngle(a.rotation().conjugate() * m.rotation());
    const double d_mb = RotationAngle(m.rotation().conjugate() * b.rotation());
    EXPECT_NEAR(d_am, d_mb, 1e-7);
    EXPECT_TRUE(m.translation().isApprox(0.5 * (a.translation() + b.translation()), 1e-12));
  }
}

TEST(PoseTest, FromMatrixReorthonormalises) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = ExpSO3(Eigen::Vector3d(0.1, 0.2, 0.3));
  T(0, 0) += 1e-7;  // as printed with few digits in a file
  T.topRightCorner<3, 1>() << 1, 2, 3;
  const Pose p = Pose::FromMatrix(T);
  EXPECT_NEAR(p.RotationMatrix().determinant(), 1.0, 1e-12);
  EXPECT_TRUE(p.translation().isApprox(Eigen::Vector3d(1, 2, 3)));
}

TEST(PoseTest, PoseErrorSplitsIntoAxes) {
  const Pose gt = Pose::FromRollPitchYaw(0.1, -0.2, 0.3, Eigen::Vector3d(5, 6, 7));
  const Pose delta = Pose::FromRollPitchYaw(DegToRad(1), DegToRad(-2), DegToRad(0.5),
                                            Eigen::Vector3d(0.03, -0.04, 0.12));
  const PoseError e = ComputePoseError(gt * delta, gt);
  EXPECT_NEAR(e.trans_m, 0.13, 1e-12);
  EXPECT_NEAR(e.trans_xyz.x(), 0.03, 1e-12);
  EXPECT_NEAR(e.trans_xyz.y(), -0.04, 1e-12);
  EXPECT_NEAR(RadToDeg(e.rpy_rad[0]), 1, 1e-9);
  EXPECT_NEAR(RadToDeg(e.rpy_rad[1]), -2, 1e-9);
  EXPECT_NEAR(RadToDeg(e.rpy_rad[2]), 0.5, 1e-9);
  EXPECT_NEAR(e.rot_rad, delta.RotationVector().norm(), 1e-12);
  EXPECT_GT(e.rot_deg(), 2.0);
}

TEST(PoseTest, MeanPoseAveragesTranslationsAndSmallTurnsWhateverTheQuaternionSigns) {
  const Pose centre(QuaternionFromRollPitchYaw(0.1, -0.2, 1.0), Eigen::Vector3d(1, 2, 3));
  // Two turns of +-0.02 rad about one axis and shifts of +-0.1 m: the mean is the centre.
  const Eigen::Vector3d axis = Eigen::Vector3d(1, 2, -1).normalized();
  const Pose a = centre * Pose(QuaternionFromRotationVector(0.02 * axis), Eigen::Vector3d(0.1, 0, 0));
  Pose b = centre * Pose(QuaternionFromRotationVector(-0.02 * axis), Eigen::Vector3d(-0.1, 0, 0));
  // The same rotation written with the other sign must not cancel it out.
  b.set_rotation(Eigen::Quaterniond(-b.rotation().coeffs()));
  const Pose mean = MeanPose({a, b});
  EXPECT_NEAR((mean.translation() - 0.5 * (a.translation() + b.translation())).norm(), 0, 1e-12);
  EXPECT_LT(mean.rotation().angularDistance(centre.rotation()), 1e-9);
  // Weights: three times a's weight moves the turn three quarters of the way to a's
  // (to first order) and the translation exactly so.
  const Pose weighted = MeanPose({a, b}, {3, 1});
  EXPECT_NEAR((weighted.translation() - (0.75 * a.translation() + 0.25 * b.translation())).norm(), 0, 1e-12);
  const Eigen::Vector3d turn = RotationVectorFromQuaternion(centre.rotation().inverse() * weighted.rotation());
  EXPECT_NEAR((turn - 0.01 * axis).norm(), 0, 1e-6);
  EXPECT_TRUE(MeanPose({}).translation().isZero());
}

TEST(PoseTest, NonFiniteIsDetected) {
  Pose p;
  EXPECT_TRUE(p.IsFinite());
  p.set_translation(Eigen::Vector3d(0, std::nan(""), 0));
  EXPECT_FALSE(p.IsFinite());
}

}  // namespace
}  // namespace camloc
