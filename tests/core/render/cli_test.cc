// camloc-cli render on a real KITTI frame: the PNG holds the renderer's depth in mm.
#include <gtest/gtest.h>

#include <filesystem>

#include "core/io/calibration_io.h"
#include "core/io/image_io.h"
#include "core/io/point_cloud_io.h"
#include "core/render/depth_renderer.h"
#include "tests/testing/testing.h"

namespace camloc::render {
namespace {

int RunCli(const std::string& args) {
  return testing::RunCommand(std::string(CAMLOC_CLI_PATH) + " render " + args + " --quiet");
}

TEST(RenderCli, KittiFrameMatchesTheLibrary) {
  const std::string bin = testing::RealDataPath("kitti_object/velodyne/000001.bin");
  const std::string calib_txt = testing::RealDataPath("kitti_object/calib/000001.txt");
  const std::string dir = testing::MakeTempDir("render_cli");
  const std::string out = dir + "/d.png", preview = dir + "/p.png";
  ASSERT_EQ(RunCli("--map " + bin + " --calib " + calib_txt + " --width 1242 --height 375 --out " +
                   out + " --preview " + preview),
            0);
  auto depth = io::ReadDepth(out);
  ASSERT_TRUE(depth.ok()) << depth.message();
  ASSERT_EQ(depth->cols, 1242);
  ASSERT_EQ(depth->rows, 375);
  auto calib = io::ReadCalibration(calib_txt, 1242, 375);
  auto cloud = io::ReadPointCloud(bin);
  ASSERT_TRUE(calib.ok() && cloud.ok());
  RenderOptions opt;  // the CLI's defaults
  opt.far_m = 200.0;
  auto ref = RenderPoints(*cloud, calib->camera, calib->camera_from_lidar, opt);
  ASSERT_TRUE(ref.ok());
  // 16-bit millimetres saturate at 65.535 m.
  cv::Mat expected = cv::min(ref->depth, 65.535);
  cv::Mat diff;
  cv::absdiff(*depth, expected, diff);
  double max_diff = 0;
  cv::minMaxLoc(diff, nullptr, &max_diff);
  EXPECT_LE(max_diff, 0.0005 + 1e-5);  // millimetre rounding, float32 at tens of metres
  EXPECT_EQ(cv::countNonZero(*depth > 0), cv::countNonZero(ref->depth > 0));
  EXPECT_GT(cv::countNonZero(*depth > 0), 15000);
  auto prev = io::ReadColorImage(preview);
  ASSERT_TRUE(prev.ok()) << prev.message();
  EXPECT_EQ(prev->cols, 1242);
  EXPECT_GT(prev->rows, 375);  // the scale bar strip

  // With a pose (world_from_camera, identity) the map is taken in the camera frame.
  ASSERT_EQ(RunCli("--map " + bin + " --calib " + calib_txt + " --width 1242 --height 375 --pose \"0 0 0 0 0 0 1\" --out " + out), 0);
  // --intensity-out: KITTI reflectance at exactly the depth's pixels.
  const std::string grey = dir + "/i.png";
  ASSERT_EQ(RunCli("--map " + bin + " --calib " + calib_txt + " --width 1242 --height 375 --out " + out +
                   " --intensity-out " + grey),
            0);
  auto g = io::ReadImageUnchanged(grey);
  ASSERT_TRUE(g.ok()) << g.message();
  ASSERT_EQ(g->type(), CV_8UC1);
  EXPECT_EQ(cv::countNonZero(*g), cv::countNonZero(ref->depth > 0));
  double g_max = 0;
  cv::minMaxLoc(*g, nullptr, &g_max);
  EXPECT_EQ(g_max, 255.0);  // the 99th percentile and above
  // Errors: missing size for KITTI, bad pose, missing file.
  EXPECT_EQ(RunCli("--map " + bin + " --calib " + calib_txt + " --out " + out + " 2>/dev/null"), 1);
  EXPECT_EQ(RunCli("--map " + bin + " --calib " + calib_txt + " --width 1242 --height 375 --pose \"0 0 0 1\" --out " + out + " 2>/dev/null"), 1);
  EXPECT_EQ(RunCli("--map " + dir + "/missing.bin --calib " + calib_txt + " --width 1242 --height 375 --out " + out + " 2>/dev/null"), 1);
  EXPECT_EQ(RunCli("--map " + bin + " --calib " + calib_txt + " --inpaint bilinear --out " + out + " 2>/dev/null"), 2);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace camloc::render
