#include "core/geometry/camera.h"

#include <gtest/gtest.h>

#include <random>

namespace camloc {
namespace {

TEST(CameraTest, ProjectUnprojectRoundTrip) {
  const PinholeCamera cam(500, 510, 319.5, 239.5, 640, 480);
  ASSERT_TRUE(cam.Check().ok());
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector2d uv(u(rng) * 639, u(rng) * 479);
    const double z = 0.5 + 50 * u(rng);
    const Eigen::Vector3d p = cam.Unproject(uv, z);
    EXPECT_NEAR(p.z(), z, 1e-12);
    EXPECT_TRUE(cam.Project(p).isApprox(uv, 1e-10));
  }
}

TEST(CameraTest, PrincipalPointAndFocalLength) {
  const PinholeCamera cam(500, 500, 320, 240, 640, 480);
  EXPECT_TRUE(cam.Project({0, 0, 3}).isApprox(Eigen::Vector2d(320, 240)));
  // One metre right at 10 m: 50 px right.
  EXPECT_TRUE(cam.Project({1, 0, 10}).isApprox(Eigen::Vector2d(370, 240)));
  Eigen::Vector2d uv;
  EXPECT_FALSE(cam.ProjectToImage({0, 0, -1}, &uv));  // behind
  EXPECT_FALSE(cam.ProjectToImage({100, 0, 1}, &uv));  // outside
  EXPECT_TRUE(cam.ProjectToImage({0.1, 0.1, 1}, &uv));
}

TEST(CameraTest, DistortionRoundTrip) {
  Distortion d;
  d.k1 = -0.28;
  d.k2 = 0.07;
  d.p1 = 0.0008;
  d.p2 = -0.0003;
  d.k3 = -0.01;
  const PinholeCamera cam(700, 700, 600, 180, 1242, 375, d);
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector2d uv(100 + u(rng) * 1000, 20 + u(rng) * 330);
    const Eigen::Vector3d p = cam.Unproject(uv, 7.0);
    EXPECT_TRUE(cam.Project(p).isApprox(uv, 1e-6)) << uv.transpose();
  }
  // Distortion moves off-centre points.
  const PinholeCamera undist(700, 700, 600, 180, 1242, 375);
  EXPECT_GT((cam.Project({1, 0.2, 2}) - undist.Project({1, 0.2, 2})).norm(), 1.0);
}

TEST(CameraTest, RescaledKeepsTheRayThroughPixelCentres) {
  const PinholeCamera cam(500, 500, 319.5, 239.5, 640, 480);
  const PinholeCamera small = cam.Rescaled(160, 120);
  EXPECT_EQ(small.width, 160);
  EXPECT_EQ(small.height, 120);
  EXPECT_DOUBLE_EQ(small.fx, 125);
  // The centre of the image stays the centre.
  EXPECT_DOUBLE_EQ(small.cx, 79.5);
  EXPECT_DOUBLE_EQ(small.cy, 59.5);
  // A point seen at pixel (u, v) is seen at ((u + .5) / 4 - .5, ...) in the small image.
  const Eigen::Vector3d p(0.7, -0.3, 4);
  const Eigen::Vector2d a = cam.Project(p), b = small.Project(p);
  EXPECT_NEAR(b.x(), (a.x() + 0.5) / 4 - 0.5, 1e-12);
  EXPECT_NEAR(b.y(), (a.y() + 0.5) / 4 - 0.5, 1e-12);
}

TEST(CameraTest, CheckRejectsBadIntrinsics) {
  EXPECT_FALSE(PinholeCamera(0, 500, 320, 240, 640, 480).Check().ok());
  EXPECT_FALSE(PinholeCamera(-1, 500, 320, 240, 640, 480).Check().ok());
  EXPECT_FALSE(PinholeCamera(500, 500, 320, 240, 0, 480).Check().ok());
  EXPECT_FALSE(PinholeCamera(500, 500, std::nan(""), 240, 640, 480).Check().ok());
  const Status s = PinholeCamera(500, 500, 320, 240, 640, -4).Check();
  EXPECT_NE(s.message().find("height=-4"), std::string::npos) << s.message();
}

}  // namespace
}  // namespace camloc
