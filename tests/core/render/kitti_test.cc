// The renderer against KITTI's own projection formula on real frames:
// x = P2 * R0_rect * Tr_velo_to_cam * X, pixel (x0 / x2, x1 / x2), depth x2.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "core/io/calibration_io.h"
#include "core/io/point_cloud_io.h"
#include "core/render/depth_renderer.h"
#include "tests/testing/testing.h"

namespace camloc::render {
namespace {

void CheckFrame(const std::string& id, int width, int height) {
  auto calib = io::ReadCalibration(testing::RealDataPath("kitti_object/calib/" + id + ".txt"), width, height);
  ASSERT_TRUE(calib.ok()) << calib.message();
  ASSERT_TRUE(calib->kitti.has_value());
  auto cloud = io::ReadPointCloud(testing::RealDataPath("kitti_object/velodyne/" + id + ".bin"));
  ASSERT_TRUE(cloud.ok()) << cloud.message();
  RenderOptions opt;
  opt.near_m = 0.5;
  opt.far_m = INFINITY;
  auto res = RenderPoints(*cloud, calib->camera, calib->camera_from_lidar, opt);
  ASSERT_TRUE(res.ok()) << res.message();

  // The formula in double, independent of the renderer and of Pose.
  const auto& k = *calib->kitti;
  Eigen::Matrix4d R0 = Eigen::Matrix4d::Identity(), Tr = Eigen::Matrix4d::Identity();
  R0.topLeftCorner<3, 3>() = k.R0_rect;
  Tr.topRows<3>() = k.Tr_velo_to_cam;
  const Eigen::Matrix<double, 3, 4> M = k.P[2] * R0 * Tr;
  std::map<int64_t, double> nearest;  // pixel -> smallest depth
  std::map<int64_t, bool> ambiguous;  // a point within 1e-3 px of a pixel border
  for (const auto& p : cloud->xyz) {
    const Eigen::Vector3d x = M * p.cast<double>().homogeneous();
    const double w = x[2];
    if (w < opt.near_m + 1e-3) continue;
    const double u = x[0] / w, v = x[1] / w;
    if (u < -0.5 || v < -0.5 || u >= width - 0.5 || v >= height - 0.5) continue;
    const int iu = static_cast<int>(std::floor(u + 0.5)), iv = static_cast<int>(std::floor(v + 0.5));
    const int64_t key = static_cast<int64_t>(iv) * width + iu;
    const double fu = u + 0.5 - std::floor(u + 0.5), fv = v + 0.5 - std::floor(v + 0.5);
    if (fu < 1e-3 || fu > 1 - 1e-3 || fv < 1e-3 || fv > 1 - 1e-3) {
      // It could land on either side: neither neighbour can be checked.
      for (int dv = -1; dv <= 1; ++dv)
        for (int du = -1; du <= 1; ++du) ambiguous[key + dv * width + du] = true;
    }
    auto it = nearest.find(key);
    if (it == nearest.end() || w < it->second) nearest[key] = w;
  }
  int checked = 0;
  for (const auto& [key, w] : nearest) {
    if (ambiguous.count(key)) continue;
    const int iu = static_cast<int>(key % width), iv = static_cast<int>(key / width);
    EXPECT_NEAR(res->depth.at<float>(iv, iu), w, 1e-4 * w) << "frame " << id << " pixel " << iu << "," << iv;
    ++checked;
  }
  EXPECT_GT(checked, 15000);
  // No pixel is drawn where the formula puts no point.
  int stray = 0;
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) {
      const int64_t key = static_cast<int64_t>(v) * width + u;
      if (res->depth.at<float>(v, u) > 0 && !nearest.count(key) && !ambiguous.count(key)) ++stray;
    }
  EXPECT_EQ(stray, 0);
  EXPECT_EQ(res->points_drawn, cv::countNonZero(res->depth > 0));
}

TEST(KittiProjection, DepthAtProjectedPixelEqualsCameraZ) {
  CheckFrame("000000", 1224, 370);
  CheckFrame("000001", 1242, 375);
  CheckFrame("000002", 1242, 375);
}

}  // namespace
}  // namespace camloc::render
