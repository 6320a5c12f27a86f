#include "core/sim/camera_render.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "core/geometry/perturb.h"
#include "core/render/depth_renderer.h"
#include "core/sim/lidar.h"
#include "core/sim/paths.h"

namespace camloc::sim {
namespace {

// Forward-facing camera 1.35 m above the floor (camera z = vehicle x, x = -y, y = -z).
Pose ForwardCamera() {
  Eigen::Matrix3d R;
  R << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return Pose(R, Eigen::Vector3d(1.6, 0, 1.35));
}

class CameraTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto g = BuildGarage(GarageOptions::Tiny(), 8);
    ASSERT_TRUE(g.ok());
    garage_ = *g;
    for (int t = 0; t < 2; ++t) {
      worlds_.push_back(std::make_unique<World>(BuildWorld(garage_, MakeCollectionTime(*garage_, t))));
      auto s = RayScene::Build(worlds_.back()->mesh);
      ASSERT_TRUE(s.ok());
      scenes_.push_back(*s);
    }
    auto tr = MakeVehicleTrajectory(*garage_, 0, 0, 8, TrajectoryOptions());
    ASSERT_TRUE(tr.ok());
    vehicle_ = *tr;
  }
  std::shared_ptr<const Garage> garage_;
  std::vector<std::unique_ptr<World>> worlds_;
  std::vector<std::shared_ptr<RayScene>> scenes_;
  Trajectory vehicle_;
  PinholeCamera cam_{125, 125, 79.5, 59.5, 160, 120};
};

TEST_F(CameraTest, RendersANonBlankImageWithDepth) {
  CameraRenderer r(*worlds_[0], scenes_[0], CameraRenderOptions());
  cv::Mat depth;
  RenderStats stats;
  const cv::Mat img = r.Render(cam_, vehicle_.poses[2] * ForwardCamera(), 1, &depth, &stats);
  ASSERT_EQ(img.type(), CV_8UC3);
  ASSERT_EQ(img.cols, 160);
  cv::Scalar mean, sd;
  cv::meanStdDev(img, mean, sd);
  EXPECT_GT(mean[0], 20);   // lit, not black
  EXPECT_LT(mean[0], 235);  // not white
  EXPECT_GT(sd[0], 8);      // has structure
  // Indoors: nearly every pixel sees a surface within the garage.
  EXPECT_GT(cv::countNonZero(depth > 0), 0.9 * depth.total());
  double dmax;
  cv::minMaxLoc(depth, nullptr, &dmax);
  EXPECT_LT(dmax, std::hypot(garage_->width_m, garage_->depth_m) + 1);
  EXPECT_EQ(stats.primary_rays, 160 * 120);
  EXPECT_GT(stats.shadow_rays, 0);
}

TEST_F(CameraTest, ImagesDifferBetweenCollectionTimes) {
  CameraRenderer r0(*worlds_[0], scenes_[0], CameraRenderOptions());
  CameraRenderer r1(*worlds_[1], scenes_[1], CameraRenderOptions());
  double total = 0;
  for (int f : {1, 4, 6}) {
    const Pose pose = vehicle_.poses[f] * ForwardCamera();
    cv::Mat a = r0.Render(cam_, pose, f), b = r1.Render(cam_, pose, f), d;
    cv::absdiff(a, b, d);
    total += cv::mean(d)[0] / 3;
  }
  EXPECT_GT(total, 4.0);  // mean absolute difference in grey levels per frame
}

TEST_F(CameraTest, SameSeedSameBytesForAnyThreadCount) {
  CameraRenderOptions one, two;
  one.threads = 1;
  two.threads = 2;
  CameraRenderer r1(*worlds_[1], scenes_[1], one), r2(*worlds_[1], scenes_[1], two);
  const Pose pose = vehicle_.poses[3] * ForwardCamera();
  const cv::Mat a = r1.Render(cam_, pose, 42), b = r2.Render(cam_, pose, 42), c = r2.Render(cam_, pose, 43);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a, c, cv::NORM_L1), 0.0);  // another frame seed, other noise
}

// The map's depth edges as the renderer draws them (occlusion-filtered, gaps filled from
// the nearest drawn pixel): pixels in front of a depth jump of more than 1 m and 20 % to
// one of their 4-neighbours. Returns the median distance in pixels from those edge pixels
// to the nearest Canny edge of the image (a median chamfer distance), or a huge value
// when the view has too few depth edges to say.
double MedianEdgeDistance(const render::DepthRenderer& renderer, const PinholeCamera& cam, const cv::Mat& image,
                          const Pose& world_from_camera) {
  cv::Mat gray, edges, dist;
  cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  cv::GaussianBlur(gray, gray, cv::Size(3, 3), 0);
  cv::Canny(gray, edges, 30, 80);
  cv::Mat inv = 255 - edges;
  cv::distanceTransform(inv, dist, cv::DIST_L2, 3);
  render::RenderOptions ro;
  ro.occlusion_filter = true;
  ro.inpaint = render::Inpaint::kNearest;
  ro.inpaint_radius_px = 2;
  ro.near_m = 0.3;
  auto r = renderer.Render(cam, world_from_camera.Inverse(), ro);
  if (!r.ok()) return 1e9;
  const cv::Mat& depth = r->depth;
  std::vector<float> d;
  for (int y = 1; y < cam.height - 1; ++y)
    for (int x = 1; x < cam.width - 1; ++x) {
      const float z = depth.at<float>(y, x);
      if (z <= 0) continue;
      bool edge = false;
      for (auto [dx, dy] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
        const float q = depth.at<float>(y + dy, x + dx);
        if (q > z + 1.0f && q > 1.2f * z) edge = true;
      }
      if (edge) d.push_back(dist.at<float>(y, x));
    }
  if (d.size() < 20) return 1e9;
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  return d[d.size() / 2];
}

TEST_F(CameraTest, MapEdgesFallOnImageEdgesAtTheTruePoseOnly) {
  SurveyOptions so;
  so.scan_spacing_m = 2.0;
  so.seed = 3;
  auto survey = RunSurvey(*worlds_[0], *scenes_[0], so);
  ASSERT_TRUE(survey.ok());
  render::DepthRenderer renderer(survey->map);
  CameraRenderer r(*worlds_[0], scenes_[0], CameraRenderOptions());
  const PinholeCamera cam(250, 250, 159.5, 119.5, 320, 240);
  PoseSampler sampler(17);
  double truth = 0, perturbed = 0;
  int frames = 0;
  for (int f : {1, 3, 5, 7}) {
    const Pose pose = vehicle_.poses[f] * ForwardCamera();
    const cv::Mat img = r.Render(cam, pose, f);
    const double t = MedianEdgeDistance(renderer, cam, img, pose);
    double p = 0;
    for (int k = 0; k < 3; ++k)
      p += MedianEdgeDistance(renderer, cam, img, sampler.Perturb(pose, PerturbationRange::Symmetric(0.5, 5.0))) / 3;
    if (t > 1e8 || p > 1e8) continue;  // a frame without depth edges
    truth += t;
    perturbed += p;
    ++frames;
  }
  ASSERT_GE(frames, 2);
  truth /= frames;
  perturbed /= frames;
  RecordProperty("edge_distance_true_px", std::to_string(truth));
  RecordProperty("edge_distance_perturbed_px", std::to_string(perturbed));
  std::printf("median distance from map depth edges to image edges (320x240): %.2f px at the true pose, %.2f px "
              "at poses perturbed by up to 0.5 m and 5 deg (%.1fx)\n", truth, perturbed, perturbed / truth);
  // Map points sit within a voxel (0.1 m) of the surface and the edge test marks the
  // pixel in front of a jump: about 1-2 px at 320x240.
  EXPECT_LT(truth, 3.0);
  EXPECT_GT(perturbed, 3.0 * truth);
}

TEST(CameraOptionsTest, BadOptionsAreRejected) {
  CameraRenderOptions o;
  o.shadow_lights = -1;
  EXPECT_NE(o.Check().message().find("shadow"), std::string::npos);
  o = CameraRenderOptions();
  o.vignetting = 2;
  EXPECT_FALSE(o.Check().ok());
}

}  // namespace
}  // namespace camloc::sim
