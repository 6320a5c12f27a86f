#include "core/render/depth_renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>
#include <thread>

#include "tests/testing/testing.h"

namespace camloc::render {
namespace {

// 640x480, principal point on a pixel centre so that hand-computed pixels are exact.
PinholeCamera Cam() { return PinholeCamera(500, 500, 320, 240, 640, 480); }

int CountDrawn(const cv::Mat& depth) { return cv::countNonZero(depth > 0); }

// A grid of points on the plane z = depth (camera frame), spacing `step` metres.
PointCloud FrontPlane(double depth, double half, double step) {
  PointCloud c;
  const int n = static_cast<int>(std::lround(2 * half / step));
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j)
      c.xyz.emplace_back(static_cast<float>(-half + i * step), static_cast<float>(-half + j * step),
                         static_cast<float>(depth));
  return c;
}

TEST(DepthRenderer, PlaneAtKnownDistanceGivesExactDepth) {
  // 1 mm spacing at 4 m is 0.125 px: every pixel of the plane's footprint gets points.
  const PointCloud plane = FrontPlane(4.0, 1.0, 0.002);
  DepthRenderer r(plane);
  auto res = r.Render(Cam(), Pose::Identity());
  ASSERT_TRUE(res.ok()) << res.message();
  const cv::Mat& d = res->depth;
  ASSERT_EQ(d.type(), CV_32FC1);
  ASSERT_EQ(d.cols, 640);
  ASSERT_EQ(d.rows, 480);
  // The plane spans x in [-1, 1] m at 4 m: u in [320 - 125, 320 + 125].
  int inside = 0;
  for (int y = 0; y < 480; ++y)
    for (int x = 0; x < 640; ++x) {
      const float v = d.at<float>(y, x);
      const bool in_footprint = std::abs(x - 320) <= 124 && std::abs(y - 240) <= 124;
      const bool outside = std::abs(x - 320) > 126 || std::abs(y - 240) > 126;
      if (in_footprint) {
        EXPECT_EQ(v, 4.0f) << x << "," << y;
        ++inside;
      }
      if (outside) EXPECT_EQ(v, 0.0f) << x << "," << y;
    }
  EXPECT_EQ(inside, 249 * 249);
  EXPECT_EQ(res->points_drawn, CountDrawn(d));
  EXPECT_EQ(res->points_in_frustum, static_cast<int64_t>(plane.size()));
}

TEST(DepthRenderer, BoxCornersLandOnTheExpectedPixels) {
  // World: x forward, y left, z up. Camera at the origin looking along world x:
  // camera x = -world y, camera y = -world z, camera z = world x.
  Eigen::Matrix3d R;
  R << 0, -1, 0, 0, 0, -1, 1, 0, 0;
  const Pose camera_from_world(R, Eigen::Vector3d(0, 0, 0));
  PointCloud box;
  for (float x : {10.0f, 12.0f})
    for (float y : {-1.0f, 1.0f})
      for (float z : {-1.0f, 1.0f}) box.xyz.emplace_back(x, y, z);
  auto res = DepthRenderer(box).Render(Cam(), camera_from_world);
  ASSERT_TRUE(res.ok()) << res.message();
  // At 10 m, +-1 m is +-50 px; at 12 m it is +-41.67 px, rounding to 42 and 41 (278, 362).
  const int near_u[2] = {370, 270}, far_u[2] = {362, 278};  // world y = -1 is camera x = +1
  const int near_v[2] = {290, 190}, far_v[2] = {282, 198};  // world z = -1 is camera y = +1
  for (int iy = 0; iy < 2; ++iy)
    for (int iz = 0; iz < 2; ++iz) {
      EXPECT_EQ(res->depth.at<float>(near_v[iz], near_u[iy]), 10.0f);
      EXPECT_EQ(res->depth.at<float>(far_v[iz], far_u[iy]), 12.0f);
    }
  EXPECT_EQ(CountDrawn(res->depth), 8);
  EXPECT_EQ(res->points_drawn, 8);
}

TEST(DepthRenderer, ClipsNearAndFarAndNeverDrawsPointsBehind) {
  PointCloud c;
  // One point per depth, each on its own pixel column (u = 320 + 100 x / z).
  const float depths[] = {0.05f, 0.1f, 0.5f, 5.0f, 50.0f, 100.0f, 150.0f};
  for (int i = 0; i < 7; ++i) c.xyz.emplace_back(0.002f * (i - 3) * depths[i], 0.0f, depths[i]);
  // Behind the camera: x/z and y/z inside the image, z < 0.
  c.xyz.emplace_back(0.0f, 0.0f, -5.0f);
  c.xyz.emplace_back(1.0f, 0.5f, -3.0f);
  c.xyz.emplace_back(0.0f, 0.0f, 0.0f);
  RenderOptions opt;
  opt.near_m = 0.1;
  opt.far_m = 100.0;
  auto res = DepthRenderer(c).Render(Cam(), Pose::Identity(), opt);
  ASSERT_TRUE(res.ok()) << res.message();
  for (int i = 0; i < 7; ++i) {
    const int u = 320 + (i - 3);
    const float expected = (depths[i] >= 0.1f && depths[i] <= 100.0f) ? depths[i] : 0.0f;
    EXPECT_EQ(res->depth.at<float>(240, u), expected) << "depth " << depths[i];
  }
  EXPECT_EQ(CountDrawn(res->depth), 5);  // 0.1 and 100 are inside: clipping is inclusive
  EXPECT_EQ(res->points_drawn, 5);
  // Behind the camera, even with the smallest near plane.
  PointCloud behind;
  behind.xyz = {{0, 0, -5}, {1, 0.5f, -3}, {-0.001f, 0, -1e-3f}};
  opt.near_m = 1e-6;
  opt.far_m = INFINITY;
  auto b = DepthRenderer(behind).Render(Cam(), Pose::Identity(), opt);
  ASSERT_TRUE(b.ok());
  EXPECT_EQ(CountDrawn(b->depth), 0);
  EXPECT_EQ(b->points_in_frustum, 0);
}

TEST(DepthRenderer, NearestPointWinsEachPixel) {
  PointCloud c;
  c.xyz = {{0, 0, 9}, {0, 0, 3}, {0, 0, 6}};
  c.intensity = {90, 30, 60};
  RenderOptions opt;
  opt.intensity = true;
  auto res = DepthRenderer(c).Render(Cam(), Pose::Identity(), opt);
  ASSERT_TRUE(res.ok());
  EXPECT_EQ(res->depth.at<float>(240, 320), 3.0f);
  ASSERT_FALSE(res->intensity.empty());
  EXPECT_EQ(res->intensity.at<float>(240, 320), 30.0f);
  EXPECT_EQ(res->points_drawn, 1);
  EXPECT_EQ(res->points_in_frustum, 3);
}

TEST(DepthRenderer, SplatRadiusFillsDiskOrSquareAndNearerWins) {
  PointCloud c;
  c.xyz = {{0, 0, 5}};
  RenderOptions opt;
  opt.splat_radius_px = 2;
  opt.splat_shape = SplatShape::kDisk;
  DepthRenderer r(c);
  auto disk = r.Render(Cam(), Pose::Identity(), opt);
  ASSERT_TRUE(disk.ok());
  // Pixels with dx^2 + dy^2 <= 4: 13.
  EXPECT_EQ(CountDrawn(disk->depth), 13);
  EXPECT_EQ(disk->depth.at<float>(242, 320), 5.0f);
  EXPECT_EQ(disk->depth.at<float>(242, 321), 0.0f);
  EXPECT_EQ(disk->depth.at<float>(241, 321), 5.0f);
  opt.splat_shape = SplatShape::kSquare;
  auto sq = r.Render(Cam(), Pose::Identity(), opt);
  ASSERT_TRUE(sq.ok());
  EXPECT_EQ(CountDrawn(sq->depth), 25);
  EXPECT_EQ(sq->depth.at<float>(242, 322), 5.0f);
  opt.splat_radius_px = 0;
  EXPECT_EQ(CountDrawn(r.Render(Cam(), Pose::Identity(), opt)->depth), 1);

  // A nearer point two pixels to the right: its splat wins the overlap.
  PointCloud two;
  two.xyz = {{0, 0, 5}, {2.0f * 2 / 500, 0, 2}};  // u = 320 + 2
  opt.splat_radius_px = 2;
  opt.splat_shape = SplatShape::kSquare;
  auto t = DepthRenderer(two).Render(Cam(), Pose::Identity(), opt);
  ASSERT_TRUE(t.ok());
  EXPECT_EQ(t->depth.at<float>(240, 318), 5.0f);
  EXPECT_EQ(t->depth.at<float>(240, 319), 5.0f);
  EXPECT_EQ(t->depth.at<float>(240, 320), 2.0f);
  EXPECT_EQ(t->depth.at<float>(240, 324), 2.0f);
  EXPECT_EQ(t->points_drawn, 2);
  // Hidden entirely behind a nearer splat: not drawn.
  two.xyz = {{0, 0, 5}, {0, 0, 2}, {1.0f / 500 * 5, 0, 5}};  // third one pixel right, far
  auto h = DepthRenderer(two).Render(Cam(), Pose::Identity(), opt);
  ASSERT_TRUE(h.ok());
  EXPECT_EQ(h->points_drawn, 2);  // the far centre point loses every pixel
}

TEST(DepthRenderer, SplatOfAPointJustOutsideTheImageReachesIn) {
  PointCloud c;
  c.xyz = {{(-1 - 320) * 4.0f / 500, 0, 4}};  // u = -1
  RenderOptions opt;
  opt.splat_radius_px = 2;
  opt.splat_shape = SplatShape::kSquare;
  auto res = DepthRenderer(c).Render(Cam(), Pose::Identity(), opt);
  ASSERT_TRUE(res.ok());
  EXPECT_EQ(CountDrawn(res->depth), 5 * 2);  // columns 0 and 1
  EXPECT_EQ(res->depth.at<float>(240, 1), 4.0f);
  EXPECT_EQ(res->points_drawn, 1);
  opt.splat_radius_px = 0;
  EXPECT_EQ(CountDrawn(DepthRenderer(c).Render(Cam(), Pose::Identity(), opt)->depth), 0);
}

// A sparse near wall (points every 4 px) in front of a dense far wall.
struct TwoWalls {
  PointCloud cloud;
  int near_px_half = 100;  // near wall spans u, v in [320 - 100, 320 + 100]
};
TwoWalls MakeTwoWalls() {
  TwoWalls w;
  const double f = 500, zn = 5, zf = 15;
  for (int j = -100; j <= 100; j += 4)
    for (int i = -100; i <= 100; i += 4)
      w.cloud.xyz.emplace_back(static_cast<float>(i * zn / f), static_cast<float>(j * zn / f),
                               static_cast<float>(zn));
  for (int j = -200; j <= 200; ++j)
    for (int i = -300; i <= 300; ++i)
      w.cloud.xyz.emplace_back(static_cast<float>(i * zf / f), static_cast<float>(j * zf / f),
                               static_cast<float>(zf));
  return w;
}

TEST(DepthRenderer, OcclusionFilterRemovesFarWallSeenThroughGaps) {
  const TwoWalls w = MakeTwoWalls();
  DepthRenderer r(w.cloud);
  RenderOptions opt;
  auto plain = r.Render(Cam(), Pose::Identity(), opt);
  opt.occlusion_filter = true;
  opt.occlusion_window_px = 9;
  auto filt = r.Render(Cam(), Pose::Identity(), opt);
  ASSERT_TRUE(plain.ok() && filt.ok()) << filt.message();
  int far_in_plain = 0, far_in_filt = 0, near_plain = 0, near_filt = 0, far_out_plain = 0,
      far_out_filt = 0;
  for (int y = 0; y < 480; ++y)
    for (int x = 0; x < 640; ++x) {
      const float a = plain->depth.at<float>(y, x), b = filt->depth.at<float>(y, x);
      const bool interior = std::abs(x - 320) < 100 && std::abs(y - 240) < 100;
      const bool clear = std::abs(x - 320) > 110 || std::abs(y - 240) > 110;
      near_plain += a == 5.0f;
      near_filt += b == 5.0f;
      if (interior) {
        far_in_plain += a == 15.0f;
        far_in_filt += b == 15.0f;
      }
      if (clear) {
        far_out_plain += a == 15.0f;
        far_out_filt += b == 15.0f;
      }
    }
  // Without the filter 15 of every 16 interior pixels show the far wall.
  EXPECT_GT(far_in_plain, 30000);
  EXPECT_EQ(far_in_filt, 0);
  // Every near point stays; the far wall beside the near one stays.
  EXPECT_EQ(near_plain, 51 * 51);
  EXPECT_EQ(near_filt, 51 * 51);
  EXPECT_GT(far_out_plain, 100000);
  EXPECT_EQ(far_out_filt, far_out_plain);
  EXPECT_LT(filt->points_drawn, plain->points_drawn);
}

TEST(DepthRenderer, OcclusionFilterKeepsAReceedingFloor) {
  // A floor 1.5 m below the camera from 2 m to 40 m: nearer neighbours lie only below.
  PointCloud floor;
  for (double z = 2; z <= 40; z += 0.02)
    for (double x = -6; x <= 6; x += 0.02) floor.xyz.emplace_back(x, 1.5, z);
  DepthRenderer r(floor);
  RenderOptions opt;
  auto plain = r.Render(Cam(), Pose::Identity(), opt);
  opt.occlusion_filter = true;
  auto filt = r.Render(Cam(), Pose::Identity(), opt);
  ASSERT_TRUE(plain.ok() && filt.ok());
  EXPECT_GT(plain->points_drawn, 50000);
  EXPECT_GE(filt->points_drawn, plain->points_drawn * 99 / 100);
}

PointCloud RandomMap(std::mt19937_64& rng, int n) {
  std::uniform_real_distribution<float> u(-40, 40), h(-3, 3), i(0, 1);
  PointCloud c;
  for (int k = 0; k < n; ++k) {
    c.xyz.emplace_back(u(rng), u(rng), h(rng));
    c.intensity.push_back(i(rng));
  }
  return c;
}

void ExpectSameImages(const RenderResult& a, const RenderResult& b, const std::string& what) {
  EXPECT_EQ(cv::countNonZero(a.depth != b.depth), 0) << what;
  if (!a.intensity.empty() || !b.intensity.empty())
    EXPECT_EQ(cv::countNonZero(a.intensity != b.intensity), 0) << what;
  EXPECT_EQ(a.points_drawn, b.points_drawn) << what;
  EXPECT_EQ(a.points_in_frustum, b.points_in_frustum) << what;
}

TEST(DepthRenderer, CullingMatchesBruteForceOnRandomViews) {
  std::mt19937_64 rng(11);
  const PointCloud m = RandomMap(rng, 200000);
  map::MapIndexOptions idx;
  idx.tile_size_m = 1.5;
  DepthRenderer r(m, idx);
  PinholeCamera cam(300, 300, 159.5, 119.5, 320, 240);
  for (int trial = 0; trial < 12; ++trial) {
    const Pose camera_from_world = testing::RandomPose(rng, 20.0);
    RenderOptions opt;
    opt.intensity = true;
    opt.far_m = trial % 3 == 0 ? INFINITY : 25.0;
    opt.splat_radius_px = trial % 4;
    opt.splat_shape = trial % 2 ? SplatShape::kDisk : SplatShape::kSquare;
    opt.occlusion_filter = trial % 5 == 0;
    opt.threads = 1;
    opt.cull = false;
    auto brute = r.Render(cam, camera_from_world, opt);
    ASSERT_TRUE(brute.ok()) << brute.message();
    opt.cull = true;
    auto culled = r.Render(cam, camera_from_world, opt);
    ASSERT_TRUE(culled.ok());
    ExpectSameImages(*brute, *culled, "cull, trial " + std::to_string(trial));
    EXPECT_LE(culled->points_tested, brute->points_tested);
    opt.threads = 3;
    opt.zbuffer_merge = ZBufferMerge::kAtomicMin;
    ExpectSameImages(*brute, *r.Render(cam, camera_from_world, opt), "atomic 3 threads");
    opt.zbuffer_merge = ZBufferMerge::kPerThread;
    ExpectSameImages(*brute, *r.Render(cam, camera_from_world, opt), "per-thread 3 threads");
    // The same points without an index.
    RenderOptions one = opt;
    one.threads = 1;
    ExpectSameImages(*brute, *RenderPoints(r.index().points(), cam, camera_from_world, one),
                     "RenderPoints");
  }
}

TEST(DepthRenderer, CullingMatchesBruteForceWithDistortion) {
  std::mt19937_64 rng(5);
  const PointCloud m = RandomMap(rng, 100000);
  DepthRenderer r(m);
  PinholeCamera cam(300, 300, 159.5, 119.5, 320, 240, Distortion{-0.3, 0.1, 0.001, -0.001, 0});
  for (int trial = 0; trial < 6; ++trial) {
    const Pose camera_from_world = testing::RandomPose(rng, 20.0);
    RenderOptions opt;
    opt.cull = false;
    auto brute = r.Render(cam, camera_from_world, opt);
    opt.cull = true;
    auto culled = r.Render(cam, camera_from_world, opt);
    ASSERT_TRUE(brute.ok() && culled.ok());
    ExpectSameImages(*brute, *culled, "distortion");
  }
  // Distortion moves a point off its pinhole pixel as the formula says.
  PointCloud p;
  p.xyz = {{1.0f, 0.5f, 5.0f}};
  auto res = DepthRenderer(p).Render(cam, Pose::Identity());
  ASSERT_TRUE(res.ok());
  const Eigen::Vector2d uv = cam.Project(Eigen::Vector3d(1.0, 0.5, 5.0));
  EXPECT_EQ(res->depth.at<float>(static_cast<int>(std::lround(uv.y())), static_cast<int>(std::lround(uv.x()))), 5.0f);
}

TEST(DepthRenderer, SafeToCallFromManyThreads) {
  std::mt19937_64 rng(21);
  const DepthRenderer r(RandomMap(rng, 100000));
  const PinholeCamera cam(300, 300, 159.5, 119.5, 320, 240);
  std::vector<Pose> poses;
  std::vector<RenderResult> serial;
  RenderOptions opt;
  opt.intensity = true;
  opt.splat_radius_px = 1;
  opt.threads = 2;
  for (int i = 0; i < 8; ++i) {
    poses.push_back(testing::RandomPose(rng, 15.0));
    serial.push_back(*r.Render(cam, poses.back(), opt));
  }
  std::vector<RenderResult> parallel(8);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (int rep = 0; rep < 3; ++rep)
        for (int i = t; i < 8; i += 4) parallel[i] = *r.Render(cam, poses[i], opt);
    });
  for (auto& t : threads) t.join();
  for (int i = 0; i < 8; ++i) ExpectSameImages(serial[i], parallel[i], "view " + std::to_string(i));
}

TEST(DepthRenderer, InpaintingFillsNearDataOnly) {
  PointCloud c;
  c.xyz = {{0, 0, 5}};
  c.intensity = {7};
  RenderOptions opt;
  opt.inpaint = Inpaint::kNearest;
  opt.inpaint_radius_px = 3;
  opt.intensity = true;
  auto res = DepthRenderer(c).Render(Cam(), Pose::Identity(), opt);
  ASSERT_TRUE(res.ok()) << res.message();
  EXPECT_EQ(res->depth.at<float>(240, 323), 5.0f);
  EXPECT_EQ(res->depth.at<float>(242, 322), 5.0f);  // distance 2.83
  EXPECT_EQ(res->depth.at<float>(240, 325), 0.0f);
  EXPECT_EQ(res->depth.at<float>(243, 323), 0.0f);  // distance 4.24
  EXPECT_EQ(res->intensity.at<float>(240, 322), 7.0f);
  EXPECT_EQ(res->points_drawn, 1);

  // Navier-Stokes: a ring of constant depth closes the hole inside it with that depth.
  PointCloud ring;
  for (int k = 0; k < 720; ++k) {
    const double a = k * M_PI / 360;
    ring.xyz.emplace_back(static_cast<float>(6 * 4 * std::cos(a) / 500),
                          static_cast<float>(6 * 4 * std::sin(a) / 500), 6.0f);
  }
  opt.inpaint = Inpaint::kNavierStokes;
  opt.inpaint_radius_px = 5;
  auto ns = DepthRenderer(ring).Render(Cam(), Pose::Identity(), opt);
  ASSERT_TRUE(ns.ok()) << ns.message();
  EXPECT_NEAR(ns->depth.at<float>(240, 320), 6.0f, 1e-3);
  EXPECT_NEAR(ns->depth.at<float>(241, 318), 6.0f, 1e-3);
  EXPECT_EQ(ns->depth.at<float>(240, 340), 0.0f);  // 16 px from the ring
}

TEST(DepthRenderer, BadInputGivesClearErrors) {
  PointCloud one;
  one.xyz = {{0, 0, 5}};
  const DepthRenderer r(one);
  auto expect_error = [](const Result<RenderResult>& res, const std::string& word) {
    ASSERT_FALSE(res.ok());
    EXPECT_NE(res.message().find(word), std::string::npos) << res.message();
  };
  expect_error(DepthRenderer(PointCloud{}).Render(Cam(), Pose::Identity()), "empty");
  PointCloud nan_only;
  nan_only.xyz = {{NAN, 0, 1}};
  expect_error(DepthRenderer(nan_only).Render(Cam(), Pose::Identity()), "empty");
  expect_error(RenderPoints(PointCloud{}, Cam(), Pose::Identity()), "empty");
  Pose nan_pose;
  nan_pose.set_translation(Eigen::Vector3d(NAN, 0, 0));
  expect_error(r.Render(Cam(), nan_pose), "non-finite");
  PinholeCamera c = Cam();
  c.fx = 0;
  expect_error(r.Render(c, Pose::Identity()), "focal");
  c = Cam();
  c.fy = -500;
  expect_error(r.Render(c, Pose::Identity()), "focal");
  c = Cam();
  c.width = 0;
  expect_error(r.Render(c, Pose::Identity()), "image size");
  c = Cam();
  c.cx = NAN;
  expect_error(r.Render(c, Pose::Identity()), "finite");
  RenderOptions o;
  o.near_m = 0;
  expect_error(r.Render(Cam(), Pose::Identity(), o), "near_m");
  o = {};
  o.far_m = 0.05;
  expect_error(r.Render(Cam(), Pose::Identity(), o), "far_m");
  o = {};
  o.splat_radius_px = -1;
  expect_error(r.Render(Cam(), Pose::Identity(), o), "splat_radius_px");
  o = {};
  o.occlusion_window_px = 4;
  expect_error(r.Render(Cam(), Pose::Identity(), o), "occlusion_window_px");
  EXPECT_TRUE(ParseInpaint("ns").ok());
  EXPECT_FALSE(ParseInpaint("bilinear").ok());
  // A map too wide for the index: the reason comes back from Render.
  PointCloud wide;
  wide.xyz = {{0, 0, 0}, {1e8f, 0, 0}};
  expect_error(DepthRenderer(wide).Render(Cam(), Pose::Identity()), "indexed");
}

}  // namespace
}  // namespace camloc::render
