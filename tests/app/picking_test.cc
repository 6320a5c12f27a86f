#include "app/picking.h"

#include <gtest/gtest.h>

#include <random>

#include "core/render/depth_renderer.h"

namespace camloc::app {
namespace {

// Camera at (1, 2, 1.5) looking along world +x (camera z = world x, x = -y, y = -z).
Pose Camera() {
  Eigen::Matrix3d R;
  R << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return Pose(R, Eigen::Vector3d(1, 2, 1.5));
}

TEST(PickingTest, ProjectsAPickIntoTheImage) {
  const PinholeCamera cam(100, 100, 79.5, 59.5, 160, 120);
  PickedPoint p;
  p.world = Eigen::Vector3d(6, 2, 1.5);  // 5 m straight ahead: the principal point
  ProjectPick(cam, Camera(), &p);
  ASSERT_TRUE(p.pixel.has_value());
  EXPECT_NEAR(p.pixel->x(), 79.5, 1e-9);
  EXPECT_NEAR(p.pixel->y(), 59.5, 1e-9);
  EXPECT_NEAR(p.range_m, 5.0, 1e-12);
  EXPECT_NEAR(p.depth_m, 5.0, 1e-12);
  p.world = Eigen::Vector3d(6, 1, 1.5);  // 1 m to the right (world -y is camera +x)
  ProjectPick(cam, Camera(), &p);
  ASSERT_TRUE(p.pixel.has_value());
  EXPECT_NEAR(p.pixel->x(), 79.5 + 100 * 1.0 / 5.0, 1e-9);
  p.world = Eigen::Vector3d(-3, 2, 1.5);  // behind
  ProjectPick(cam, Camera(), &p);
  EXPECT_FALSE(p.pixel.has_value());
  EXPECT_LT(p.depth_m, 0);
  EXPECT_NE(DescribePick(p).find("behind the camera"), std::string::npos);
}

TEST(PickingTest, APixelPicksTheMapPointDrawnThere) {
  // A random cloud in front of the camera, rendered one pixel per point: every hovered
  // pixel with depth must give back a map point within half a pixel's footprint.
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> ux(3, 20), uy(-6, 10), uz(-2, 5);
  PointCloud cloud;
  for (int i = 0; i < 3000; ++i) {
    cloud.xyz.emplace_back(ux(rng), uy(rng), uz(rng));
    cloud.intensity.push_back(static_cast<float>(i % 100) / 100.0f);
  }
  const PinholeCamera cam(100, 100, 79.5, 59.5, 160, 120);
  render::DepthRenderer renderer(cloud);
  render::RenderOptions ro;
  ro.intensity = true;
  auto r = renderer.Render(cam, Camera().Inverse(), ro);
  ASSERT_TRUE(r.ok()) << r.message();
  int checked = 0;
  for (int y = 0; y < cam.height; y += 7)
    for (int x = 0; x < cam.width; x += 7) {
      auto hit = PickPixel(r->depth, r->intensity, cam, Camera(), x, y, 4);
      if (!hit) continue;
      ++checked;
      // The nearest map point to the picked position.
      double best = 1e9;
      size_t best_i = 0;
      for (size_t i = 0; i < cloud.size(); ++i) {
        const double d = (cloud.xyz[i].cast<double>() - hit->world).norm();
        if (d < best) best = d, best_i = i;
      }
      // Lateral error at most half a pixel diagonal at the point's depth.
      EXPECT_LT(best, 0.7072 * hit->depth_m / 100.0 + 1e-4) << x << "," << y;
      ASSERT_TRUE(hit->intensity.has_value());
      EXPECT_FLOAT_EQ(*hit->intensity, cloud.intensity[best_i]);
      ASSERT_TRUE(hit->pixel.has_value());
      EXPECT_LE((hit->pixel.value() - Eigen::Vector2d(x, y)).norm(), 4 * std::sqrt(2.0) + 1e-9);
    }
  EXPECT_GT(checked, 50);
}

TEST(PickingTest, NothingNearMeansNoPick) {
  const PinholeCamera cam(100, 100, 79.5, 59.5, 160, 120);
  cv::Mat depth(120, 160, CV_32F, cv::Scalar(0));
  depth.at<float>(10, 10) = 4.0f;
  EXPECT_FALSE(PickPixel(depth, {}, cam, Camera(), 100, 100, 5).has_value());
  EXPECT_FALSE(PickPixel(depth, {}, cam, Camera(), -1, 5, 5).has_value());
  EXPECT_FALSE(PickPixel(depth, {}, cam, Camera(), 160, 5, 5).has_value());
  auto hit = PickPixel(depth, {}, cam, Camera(), 13, 12, 5);
  ASSERT_TRUE(hit.has_value());
  EXPECT_FALSE(hit->intensity.has_value());
  EXPECT_NEAR(hit->depth_m, 4.0, 1e-6);
  // The nearest of two drawn pixels wins.
  depth.at<float>(14, 14) = 9.0f;
  hit = PickPixel(depth, {}, cam, Camera(), 13, 13, 5);
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->depth_m, 9.0, 1e-6);
}

TEST(PickingTest, MeasuresBetweenTwoPicks) {
  Measurement m;
  EXPECT_FALSE(m.distance_m().has_value());
  PickedPoint a, b, c;
  a.world = {0, 0, 0};
  b.world = {3, 4, 0};
  c.world = {1, 1, 1};
  m.Add(a);
  EXPECT_FALSE(m.distance_m().has_value());
  m.Add(b);
  ASSERT_TRUE(m.distance_m().has_value());
  EXPECT_DOUBLE_EQ(*m.distance_m(), 5.0);
  EXPECT_NE(m.Describe().find("A-B 5.000 m"), std::string::npos) << m.Describe();
  m.Add(c);  // a third pick starts a new measurement
  EXPECT_FALSE(m.distance_m().has_value());
  EXPECT_DOUBLE_EQ(m.a()->world.x(), 1.0);
}

}  // namespace
}  // namespace camloc::app
