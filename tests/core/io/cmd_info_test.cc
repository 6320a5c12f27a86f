// Runs the built `camloc-cli info` on every file of the real data and on broken files.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "core/io/image_io.h"
#include "tests/core/io/io_test_util.h"
#include "tests/testing/testing.h"

namespace camloc::io {
namespace {

using camloc::testing::RealDataPath;
using ::testing::HasSubstr;

struct CliRun {
  int rc = -1;
  std::string out;  // stdout, or stdout + stderr when merged
};

CliRun Cli(const std::string& args, bool merge_stderr = false) {
  const std::string cmd = std::string(CAMLOC_CLI_PATH) + " " + args + (merge_stderr ? " 2>&1" : " 2>/dev/null");
  CliRun r;
  r.rc = testing::RunCommand(cmd, &r.out);
  return r;
}

nlohmann::json InfoJson(const std::string& path) {
  const CliRun r = Cli("info '" + path + "' --json");
  EXPECT_EQ(r.rc, 0) << path;
  return nlohmann::json::parse(r.out, nullptr, /*allow_exceptions=*/false);
}

TEST(CmdInfo, VelodynePcds) {
  const std::pair<const char*, int> files[] = {{"velodyne_pcd/251370668.pcd", 69088},
                                               {"velodyne_pcd/251371071.pcd", 69792}};
  for (const auto& [name, count] : files) {
    const auto j = InfoJson(RealDataPath(name));
    ASSERT_FALSE(j.is_discarded()) << name;
    EXPECT_EQ(j["kind"], "point_cloud");
    EXPECT_EQ(j["format"], "pcd-binary");
    EXPECT_EQ(j["points"], count);
    EXPECT_EQ(j["fields"], nlohmann::json({"x", "y", "z", "intensity"}));
    EXPECT_EQ(j["dropped_non_finite"], 0);
    EXPECT_LT(j["intensity_range"][0].get<double>(), j["intensity_range"][1].get<double>());
    EXPECT_LT(j["bounds_m"]["min"][0].get<double>(), j["bounds_m"]["max"][0].get<double>());
    // One scan of a sensor tilted against the ground: no Manhattan axes, and why.
    ASSERT_TRUE(j["manhattan_axes"].is_string()) << name;
    EXPECT_THAT(j["manhattan_axes"].get<std::string>(), HasSubstr("z axis is not up")) << name;
  }
}

TEST(CmdInfo, PlyAndKittiBins) {
  auto j = InfoJson(RealDataPath("ply_pair/target.ply"));
  ASSERT_FALSE(j.is_discarded());
  EXPECT_EQ(j["format"], "ply");
  EXPECT_EQ(j["points"], 69088);
  EXPECT_EQ(j["has_intensity"], true);
  for (const char* id : {"000000", "000001", "000002"}) {
    const std::string path = RealDataPath(std::string("kitti_object/velodyne/") + id + ".bin");
    j = InfoJson(path);
    ASSERT_FALSE(j.is_discarded()) << path;
    EXPECT_EQ(j["format"], "kitti-bin");
    EXPECT_EQ(j["points_in_file"], std::filesystem::file_size(path) / 16);
  }
  // A street of buildings (KITTI 000002): the turn of its walls about the LiDAR's z axis.
  const auto& axes = j["manhattan_axes"];
  ASSERT_TRUE(axes.is_object()) << axes.dump();
  EXPECT_GE(axes["yaw_deg"].get<double>(), -45.0);
  EXPECT_LT(axes["yaw_deg"].get<double>(), 45.0);
  EXPECT_LT(axes["tilt_deg"].get<double>(), 1.0);
  EXPECT_GE(axes["wall_patches"].get<int>(), 30);
  EXPECT_GE(axes["walls_on_axes"].get<double>(), 0.3);
  EXPECT_EQ(axes["points_used"].get<size_t>(), j["points"].get<size_t>());  // under the thinning cap
}

TEST(CmdInfo, TransformIsNotATrajectory) {
  const auto j = InfoJson(RealDataPath("ply_pair/T_target_source.txt"));
  ASSERT_FALSE(j.is_discarded());
  EXPECT_EQ(j["kind"], "transform");
  EXPECT_EQ(j["convention"], "target_from_source (p_target = T * p_source)");
  EXPECT_DOUBLE_EQ(j["transform"]["translation_m"][0].get<double>(), 0.488882);
  EXPECT_NEAR(j["transform"]["rotation_angle_deg"].get<double>(), 0.7156, 1e-3);
  // Text output says the same.
  const CliRun text = Cli("info '" + RealDataPath("ply_pair/T_target_source.txt") + "'");
  EXPECT_EQ(text.rc, 0);
  EXPECT_THAT(text.out, HasSubstr("kind:                  transform"));
}

TEST(CmdInfo, KittiCalibrations) {
  for (const char* id : {"000000", "000001", "000002"}) {
    const auto j = InfoJson(RealDataPath(std::string("kitti_object/calib/") + id + ".txt"));
    ASSERT_FALSE(j.is_discarded()) << id;
    EXPECT_EQ(j["kind"], "calibration");
    EXPECT_EQ(j["format"], "kitti");
    EXPECT_EQ(j["kitti"]["camera_index"], 2);
    EXPECT_NEAR(j["kitti"]["camera_offset_m"][0].get<double>(), 0.06, 0.01);
    // The size comes from image_2/<id>.png (000000 is 1224x370, the others 1242x375).
    EXPECT_EQ(j["image_size"][0], std::string(id) == "000000" ? 1224 : 1242) << id;
  }
}

TEST(CmdInfo, Images) {
  const auto j = InfoJson(RealDataPath("kitti_object/image_2/000000.png"));
  ASSERT_FALSE(j.is_discarded());
  EXPECT_EQ(j["kind"], "image");
  EXPECT_EQ(j["size"], nlohmann::json({1224, 370}));
  EXPECT_EQ(j["channels"], 3);
  EXPECT_EQ(j["depth_type"], "8U");
}

TEST(CmdInfo, TrajectoryAndDepth) {
  test::TempDir dir;
  const std::string traj = test::WriteText(dir.File("gt.txt"),
                                           "0 0 0 0 0 0 0 1\n1 3 4 0 0 0 0 1\n2 3 4 12 0 0 0 1\n");
  auto j = InfoJson(traj);
  ASSERT_FALSE(j.is_discarded());
  EXPECT_EQ(j["kind"], "trajectory");
  EXPECT_EQ(j["format"], "tum");
  EXPECT_EQ(j["poses"], 3);
  EXPECT_DOUBLE_EQ(j["duration_s"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(j["path_length_m"].get<double>(), 17.0);

  cv::Mat depth = cv::Mat::zeros(10, 20, CV_32FC1);  // metres, 0 = no return
  depth(cv::Rect(0, 0, 10, 5)).setTo(2.5f);
  depth.at<float>(9, 19) = 40.0f;
  ASSERT_TRUE(WriteDepth(dir.File("d.png"), depth).ok());
  j = InfoJson(dir.File("d.png"));
  ASSERT_FALSE(j.is_discarded());
  EXPECT_EQ(j["depth_type"], "16U");
  EXPECT_DOUBLE_EQ(j["valid_fraction"].get<double>(), 51.0 / 200.0);
  EXPECT_NEAR(j["depth_range_m"][0].get<double>(), 2.5, 1e-6);
  EXPECT_NEAR(j["depth_range_m"][1].get<double>(), 40.0, 1e-6);
}

TEST(CmdInfo, LabelsAndBadFilesFailWithAMessage) {
  const CliRun labels = Cli("info '" + RealDataPath("kitti_object/label_2/000001.txt") + "'", true);
  EXPECT_EQ(labels.rc, 1);
  EXPECT_THAT(labels.out, HasSubstr("unsupported text file"));
  EXPECT_THAT(labels.out, HasSubstr("KITTI object labels"));

  test::TempDir dir;
  const std::string bin = test::WriteText(dir.File("cut.bin"), std::string(17, 'x'));
  const CliRun cut = Cli("info '" + bin + "'", true);
  EXPECT_EQ(cut.rc, 1);
  EXPECT_THAT(cut.out, HasSubstr("error: " + bin + ": size 17 bytes is not a multiple of 16"));

  const CliRun missing = Cli("info /nonexistent/file.pcd", true);
  EXPECT_EQ(missing.rc, 1);
  EXPECT_THAT(missing.out, HasSubstr("no such file"));

  const CliRun usage = Cli("info", true);
  EXPECT_EQ(usage.rc, 2);
}

}  // namespace
}  // namespace camloc::io
