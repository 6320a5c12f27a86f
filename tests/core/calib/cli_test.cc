// `camloc-cli calibrate` end to end on a real KITTI frame: from a perturbed extrinsic the
// refinement ends closer to the given calibration than it started (frame 000002).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/calib/calib_formats.h"
#include "core/calib/extrinsic_editor.h"
#include "tests/testing/testing.h"

namespace camloc::calib {
namespace {

using ::testing::HasSubstr;
using testing::RealDataPath;

int RunCli(const std::string& args, std::string* out) {
  return testing::RunCommand(std::string(CAMLOC_CLI_PATH) + " " + args + " 2>&1", out);
}

class CalibrateCli : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = testing::MakeTempDir("camloc-calibrate-cli"); }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string dir_;
};

TEST_F(CalibrateCli, PerturbedKittiFrameEndsCloser) {
  const std::string calib = RealDataPath("kitti_object/calib/000002.txt");
  const std::string out = dir_ + "/refined.yaml", report = dir_ + "/report.json";
  std::string log;
  // Downsampled and with few evaluations so that it takes a few seconds.
  const int rc = RunCli("calibrate --image " + RealDataPath("kitti_object/image_2/000002.png") + " --scan " +
                            RealDataPath("kitti_object/velodyne/000002.bin") + " --calib " + calib +
                            " --perturb \"0.06 -0.05 0.04 1.0 -1.2 0.8\" --method nmi --scale 0.5"
                            " --max-points 30000 --max-evaluations 150 --quiet --out " + out + " --json " + report,
                        &log);
  ASSERT_EQ(rc, 0) << log;
  std::ifstream in(report);
  const nlohmann::json j = nlohmann::json::parse(in);
  const double t0 = j["initial_error"]["trans_m"], r0 = j["initial_error"]["rot_deg"];
  const double t1 = j["final_error"]["trans_m"], r1 = j["final_error"]["rot_deg"];
  EXPECT_NEAR(t0, std::sqrt(0.06 * 0.06 + 0.05 * 0.05 + 0.04 * 0.04), 1e-9);
  // A single scan constrains the rotation well and centimetres of translation barely.
  EXPECT_LT(r1, 0.85 * r0) << log;
  EXPECT_LT(t1, t0 + 0.005) << log;
  EXPECT_GE(j["score_after"].get<double>(), j["score_before"].get<double>());
  ASSERT_EQ(j["refined_extrinsic"].size(), 4u);

  // The refined calibration was written (YAML, with the image's size) and holds the extrinsic.
  auto rig = ReadRigCalibration(out);
  ASSERT_TRUE(rig.ok()) << rig.message();
  EXPECT_EQ(rig->camera().width, 1242);
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m(r, c) = j["refined_extrinsic"][r][c];
  EXPECT_THAT(rig->camera_from_lidar(), testing::PoseNear(Pose::FromMatrix(m), 1e-6, 1e-9));
}

TEST_F(CalibrateCli, SizeMismatchAndConvert) {
  // A 1242x375 YAML calibration with the 1224x370 image of frame 000000.
  std::string log;
  const std::string yaml = dir_ + "/calib.yaml";
  auto rig = ReadRigCalibration(RealDataPath("kitti_object/calib/000001.txt"));
  ASSERT_TRUE(rig.ok());
  ASSERT_TRUE(ApplyImageSize(&*rig, 1242, 375).ok());
  ASSERT_TRUE(WriteRigCalibration(yaml, *rig, CalibFormat::kCamlocYaml).ok());
  EXPECT_EQ(RunCli("calibrate --image " + RealDataPath("kitti_object/image_2/000000.png") + " --scan " +
                       RealDataPath("kitti_object/velodyne/000000.bin") + " --calib " + yaml + " --quiet",
                   &log),
            1);
  EXPECT_THAT(log, HasSubstr("is for 1242x375 images"));
  EXPECT_THAT(log, HasSubstr("1224x370"));

  // Convert only: YAML -> OpenCalib -> KITTI keeps the extrinsic.
  ASSERT_EQ(RunCli("calibrate --calib " + yaml + " --out " + dir_ + "/cam-intrinsic.json", &log), 0) << log;
  // The camera takes the file's name.
  EXPECT_TRUE(std::filesystem::exists(dir_ + "/top_center_lidar-to-cam-extrinsic.json"));
  ASSERT_EQ(RunCli("calibrate --calib " + dir_ + "/cam-intrinsic.json --out " + dir_ + "/k.txt", &log), 0) << log;
  auto back = ReadRigCalibration(dir_ + "/k.txt");
  ASSERT_TRUE(back.ok()) << back.message();
  EXPECT_THAT(back->camera_from_lidar(), testing::PoseNear(rig->camera_from_lidar(), 1e-9, 1e-9));
}

}  // namespace
}  // namespace camloc::calib
