#include "core/io/calibration_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <Eigen/SVD>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>

#include "tests/core/io/io_test_util.h"
#include "tests/testing/testing.h"

namespace camloc::io {
namespace {

using camloc::testing::PoseNear;
using camloc::testing::RealDataPath;
using ::testing::HasSubstr;
using test::TempDir;
using test::WriteText;

Calibration SampleCalibration() {
  std::mt19937_64 rng(7);
  Calibration c;
  c.camera = PinholeCamera(712.25, 710.5, 640.125, 360.75, 1280, 720,
                           Distortion{-0.28, 0.07, 1e-4, -2e-4, 0.01});
  c.camera_from_lidar = camloc::testing::RandomPose(rng, 2.0);
  c.camera_from_vehicle = camloc::testing::RandomPose(rng, 2.0);
  return c;
}

TEST(CalibrationIo, YamlRoundTrip) {
  TempDir dir;
  const Calibration c = SampleCalibration();
  const std::string path = dir.File("calib.yaml");
  const Status st = WriteCalibrationYaml(path, c);
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_THAT(dir.Files(), ::testing::ElementsAre("calib.yaml"));
  auto back = ReadCalibration(path);
  ASSERT_TRUE(back.ok()) << back.message();
  EXPECT_EQ(back->format, "camloc-yaml");
  EXPECT_TRUE(back->size_known);
  EXPECT_EQ(back->camera.width, 1280);
  EXPECT_EQ(back->camera.height, 720);
  EXPECT_DOUBLE_EQ(back->camera.fx, c.camera.fx);
  EXPECT_DOUBLE_EQ(back->camera.fy, c.camera.fy);
  EXPECT_DOUBLE_EQ(back->camera.cx, c.camera.cx);
  EXPECT_DOUBLE_EQ(back->camera.cy, c.camera.cy);
  EXPECT_DOUBLE_EQ(back->camera.distortion.k1, c.camera.distortion.k1);
  EXPECT_DOUBLE_EQ(back->camera.distortion.p2, c.camera.distortion.p2);
  EXPECT_DOUBLE_EQ(back->camera.distortion.k3, c.camera.distortion.k3);
  EXPECT_THAT(back->camera_from_lidar, PoseNear(c.camera_from_lidar, 1e-9, 1e-12));
  ASSERT_TRUE(back->camera_from_vehicle.has_value());
  EXPECT_THAT(*back->camera_from_vehicle, PoseNear(*c.camera_from_vehicle, 1e-9, 1e-12));
  EXPECT_FALSE(back->kitti.has_value());
}

TEST(CalibrationIo, YamlWithCommentsQuotesAndBlockSequencesIsAccepted) {
  TempDir dir;
  const std::string path = WriteText(dir.File("commented.yaml"),
                                     "%YAML:1.0\n---\n# a comment\n"
                                     "camera_name: \"narrow: stereo # not a comment\"\n"
                                     "owner: bob's rig   # apostrophe in a plain value\n"
                                     "image_width: 640\nimage_height: 480\n"
                                     "tags:\n  - a\n  - b\n"
                                     "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
                                     "   data: [ 500., 0., 320.,\n      0., 500., 240.,\n      0., 0., 1. ]\n");
  auto c = ReadCalibration(path);
  ASSERT_TRUE(c.ok()) << c.message();
  EXPECT_EQ(c->camera.cx, 320.0);
}

TEST(CalibrationIo, YamlOptionalKeysAndRosStyleMatrices) {
  TempDir dir;
  // ROS camera_info style: plain maps with rows/cols/data, no !!opencv-matrix tag.
  const std::string path = WriteText(dir.File("camera_info.yml"),
                                     "%YAML:1.0\n"
                                     "image_width: 640\n"
                                     "image_height: 480\n"
                                     "camera_matrix:\n"
                                     "  rows: 3\n"
                                     "  cols: 3\n"
                                     "  data: [500.0, 0.0, 320.0, 0.0, 501.0, 240.0, 0.0, 0.0, 1.0]\n");
  auto c = ReadCalibration(path);
  ASSERT_TRUE(c.ok()) << c.message();
  EXPECT_EQ(c->camera.fx, 500.0);
  EXPECT_EQ(c->camera.fy, 501.0);
  EXPECT_EQ(c->camera.cy, 240.0);
  EXPECT_TRUE(c->camera.distortion.IsZero());
  EXPECT_THAT(c->camera_from_lidar, PoseNear(Pose::Identity(), 0.0, 0.0));
  EXPECT_FALSE(c->camera_from_vehicle.has_value());
}

struct BadYaml {
  const char* name;
  const char* text;
  const char* expected;
};

class CalibrationIoBadYaml : public ::testing::TestWithParam<BadYaml> {};

constexpr const char* kGoodK =
    "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
    "   data: [ 500., 0., 320., 0., 500., 240., 0., 0., 1. ]\n";

TEST_P(CalibrationIoBadYaml, FailsWithFileAndKey) {
  const BadYaml& c = GetParam();
  TempDir dir;
  const std::string path = WriteText(dir.File(std::string(c.name) + ".yaml"), c.text);
  auto calib = ReadCalibration(path);
  ASSERT_FALSE(calib.ok());
  EXPECT_THAT(calib.message(), HasSubstr(path));
  EXPECT_THAT(calib.message(), HasSubstr(c.expected));
}

const std::string kNoMatrix = "%YAML:1.0\nimage_width: 640\nimage_height: 480\n";
const std::string kNoWidth = std::string("%YAML:1.0\nimage_height: 480\n") + kGoodK;
const std::string kBadLidar = kNoMatrix + kGoodK +
                              "camera_from_lidar: !!opencv-matrix\n   rows: 3\n   cols: 3\n"
                              "   dt: d\n   data: [ 1., 0., 0., 0., 1., 0., 0., 0., 1. ]\n";
const std::string kNotRigid = kNoMatrix + kGoodK +
                              "camera_from_lidar: !!opencv-matrix\n   rows: 4\n   cols: 4\n"
                              "   dt: d\n   data: [ 2., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1., "
                              "0., 0., 0., 0., 1. ]\n";
const std::string kBadDist = kNoMatrix + kGoodK + "distortion_coefficients: [0.1, 0.2, 0.3]\n";
const std::string kZeroSize = std::string("%YAML:1.0\nimage_width: 0\nimage_height: 480\n") + kGoodK;
const std::string kTextWidth = std::string("%YAML:1.0\nimage_width: wide\nimage_height: 480\n") + kGoodK;

INSTANTIATE_TEST_SUITE_P(
    Malformed, CalibrationIoBadYaml,
    ::testing::Values(
        BadYaml{"missing_camera_matrix", kNoMatrix.c_str(), "missing key 'camera_matrix'"},
        BadYaml{"missing_width", kNoWidth.c_str(), "missing key 'image_width'"},
        BadYaml{"unclosed_list", "%YAML:1.0\nimage_width: [640, 480\n", "never closed"},
        // Structure OpenCV's parser is not shown (it can hang on some of it; fuzzing found one).
        BadYaml{"stray_line", "%YAML:1.0\nimage_width: 640\nncv-\n]", ":3: expected 'key: value'"},
        BadYaml{"closes_nothing", "%YAML:1.0\nimage_width: 640]\n", ":2: ']' closes nothing"},
        BadYaml{"no_space_after_colon", "%YAML:1.0\n  s:7\n", ":2: expected 'key: value'"},
        BadYaml{"empty", "", "empty file"},
        BadYaml{"lidar_3x3", kBadLidar.c_str(), ":9: key 'camera_from_lidar': is 3x3, expected a 4x4"},
        BadYaml{"not_rigid", kNotRigid.c_str(), "key 'camera_from_lidar': the 3x3 block is not a rotation"},
        BadYaml{"three_coefficients", kBadDist.c_str(),
                "key 'distortion_coefficients': 3 values, expected 5"},
        BadYaml{"zero_size", kZeroSize.c_str(), "image size must be positive"},
        BadYaml{"text_width", kTextWidth.c_str(), "key 'image_width': expected an integer"}),
    [](const ::testing::TestParamInfo<BadYaml>& info) { return std::string(info.param.name); });

// ---- KITTI ------------------------------------------------------------------------------

std::vector<Eigen::Vector3d> ReadVelodyne(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<Eigen::Vector3d> pts(bytes.size() / 16);
  for (size_t i = 0; i < pts.size(); ++i) {
    float v[4];
    std::memcpy(v, bytes.data() + 16 * i, 16);
    pts[i] = Eigen::Vector3d(v[0], v[1], v[2]);
  }
  return pts;
}

TEST(CalibrationIo, KittiObjectCalibration) {
  const std::string path = RealDataPath("kitti_object/calib/000001.txt");
  auto c = ReadCalibration(path, 1242, 375);
  ASSERT_TRUE(c.ok()) << c.message();
  EXPECT_EQ(c->format, "kitti");
  EXPECT_TRUE(c->size_known);
  EXPECT_EQ(c->camera.width, 1242);
  ASSERT_TRUE(c->kitti.has_value());
  const auto& k = *c->kitti;
  EXPECT_EQ(k.camera_index, 2);
  EXPECT_TRUE(k.has_R0_rect);
  EXPECT_TRUE(k.Tr_imu_to_velo.has_value());
  // Values as printed in the file.
  EXPECT_EQ(k.P[2](0, 3), 4.485728e+01);
  EXPECT_EQ(k.P[1](0, 3), -3.875744e+02);
  EXPECT_EQ(k.R0_rect(0, 1), 9.837760e-03);
  EXPECT_EQ(k.Tr_velo_to_cam(2, 3), -2.717806e-01);
  EXPECT_EQ(c->camera.fx, 7.215377e+02);
  EXPECT_EQ(c->camera.cx, 6.095593e+02);
  EXPECT_EQ(c->camera.cy, 1.728540e+02);

  // P2's fourth column is camera 2's offset from camera 0, seen through K: it must end up in
  // camera_from_lidar (about 6 cm along x).
  const Eigen::Vector3d offset = c->camera.K().inverse() * k.P[2].col(3);
  EXPECT_NEAR(offset.x(), 0.06, 0.005);
  const Eigen::Vector3d rect_t = k.R0_rect * k.Tr_velo_to_cam.col(3);
  EXPECT_LT((c->camera_from_lidar.translation() - (rect_t + offset)).norm(), 1e-12);

  // Without a size the intrinsics are still read, and the caller is told.
  auto no_size = ReadKittiCalibration(path);
  ASSERT_TRUE(no_size.ok()) << no_size.message();
  EXPECT_FALSE(no_size->size_known);
  EXPECT_EQ(no_size->camera.fx, c->camera.fx);
}

// KITTI's own formula x = P2 · R0_rect · Tr_velo_to_cam · X against camloc's
// camera.Project(camera_from_lidar * X) for every velodyne point of frame 000001 in front of
// the camera.
//
// Two parts. (1) The decomposition P2 = K [I | t] and the chain [I | t] R0_rect Tr: with the
// exact (file-valued) 3x4 matrix, camloc's pinhole projection reproduces KITTI's pixel to
// better than 1e-6 px. (2) camera_from_lidar is a rigid Pose: its rotation is the nearest
// rotation (SVD) of the file's 3x3 block, whose singular values differ from 1 by the
// 7-digit rounding of R0_rect and Tr. Moving a point by at most |sigma - 1| * |X| moves its
// pixel by at most about f * |sigma - 1| * |X| / z * (1 + |x/z| + |y/z|); every point must
// stay within that bound.
TEST(CalibrationIo, KittiProjectionMatchesKittiFormula) {
  auto c = ReadKittiCalibration(RealDataPath("kitti_object/calib/000001.txt"), 2, 1242, 375);
  ASSERT_TRUE(c.ok()) << c.message();
  const auto& kitti = *c->kitti;
  const Eigen::Matrix<double, 3, 4> P = kitti.ProjectionFromVelodyne();
  const Eigen::Matrix<double, 3, 4> exact = kitti.camera_from_velodyne_exact;
  const Eigen::Vector3d sigma =
      Eigen::JacobiSVD<Eigen::Matrix3d>(exact.leftCols<3>()).singularValues();
  const double dev = (sigma.array() - 1.0).abs().maxCoeff();
  EXPECT_GT(dev, 0.0);
  EXPECT_LT(dev, 1e-5);  // 7 printed digits

  const auto pts = ReadVelodyne(RealDataPath("kitti_object/velodyne/000001.bin"));
  ASSERT_EQ(pts.size(), 1924288u / 16);
  double max_exact = 0, max_rigid = 0, max_rigid_in_image = 0;
  int in_image = 0, over_bound = 0;
  for (const auto& X : pts) {
    const Eigen::Vector3d x = P * X.homogeneous();
    if (x.z() < 1.0) continue;  // behind or too close
    const Eigen::Vector2d kitti_px = x.hnormalized();
    max_exact = std::max(max_exact, (c->camera.Project(exact * X.homogeneous()) - kitti_px).norm());

    const Eigen::Vector3d p_cam = c->camera_from_lidar * X;
    const Eigen::Vector2d ours = c->camera.Project(p_cam);
    const double err = (ours - kitti_px).norm();
    max_rigid = std::max(max_rigid, err);
    const double bound = 1e-9 + c->camera.fx * dev * X.norm() / p_cam.z() *
                                    (1 + std::abs(p_cam.x() / p_cam.z()) + std::abs(p_cam.y() / p_cam.z()));
    if (err > bound) ++over_bound;
    if (c->camera.InImage(ours)) {
      ++in_image;
      max_rigid_in_image = std::max(max_rigid_in_image, err);
    }
  }
  EXPECT_GT(in_image, 10000);
  EXPECT_LT(max_exact, 1e-6) << "max pixel disagreement with the exact matrix " << max_exact;
  EXPECT_EQ(over_bound, 0);
  EXPECT_LT(max_rigid_in_image, 1e-4);
  std::printf("KITTI 000001: |sigma-1| = %.3g; max |px difference|: exact matrix %.3g px, "
              "rigid camera_from_lidar %.3g px (%.3g px for the %d points in the image)\n",
              dev, max_exact, max_rigid, max_rigid_in_image, in_image);
}

struct BadKitti {
  const char* name;
  std::string text;
  const char* expected;
};

class CalibrationIoBadKitti : public ::testing::TestWithParam<BadKitti> {};

TEST_P(CalibrationIoBadKitti, FailsWithFileLineAndKey) {
  const BadKitti& c = GetParam();
  TempDir dir;
  const std::string path = WriteText(dir.File(std::string(c.name) + ".txt"), c.text);
  auto calib = ReadCalibration(path);
  ASSERT_FALSE(calib.ok());
  EXPECT_THAT(calib.message(), HasSubstr(path));
  EXPECT_THAT(calib.message(), HasSubstr(c.expected));
}

const std::string kP2 = "P2: 700 0 600 45 0 700 170 0.2 0 0 1 0.003\n";
const std::string kR0 = "R0_rect: 1 0 0 0 1 0 0 0 1\n";
const std::string kTr = "Tr_velo_to_cam: 0 -1 0 0 0 0 -1 -0.08 1 0 0 -0.27\n";

INSTANTIATE_TEST_SUITE_P(
    Malformed, CalibrationIoBadKitti,
    ::testing::Values(
        BadKitti{"missing_tr", kP2 + kR0, "missing key 'Tr_velo_to_cam' or 'Tr_velo_cam' or 'Tr'"},
        BadKitti{"missing_p2", kR0 + kTr, "missing key 'P2' (12 values)"},
        BadKitti{"short_p2", "P2: 700 0 600 45 0 700 170 0.2 0 0 1\n" + kR0 + kTr,
                 ":1: P2 has 11 values, expected 12"},
        BadKitti{"non_numeric", kP2 + "R0_rect: 1 0 0 0 x 0 0 0 1\n" + kTr,
                 ":2: R0_rect value 5 is 'x', expected a finite number"},
        BadKitti{"no_colon", kP2 + "R0_rect 1 0 0 0 1 0 0 0 1\n" + kTr, ":2: expected 'NAME: values'"},
        BadKitti{"empty", "", "empty file"},
        BadKitti{"not_rotation", kP2 + kR0 + "Tr_velo_to_cam: 1 1 0 0 0 1 0 0 0 0 1 0\n",
                 ":3: Tr_velo_to_cam: the 3x3 block is not a rotation"},
        BadKitti{"skewed_p2", "P2: 700 0 600 45 0 700 170 0.2 0 0 2 0.003\n" + kR0 + kTr,
                 "P2 is not a rectified projection"}),
    [](const ::testing::TestParamInfo<BadKitti>& info) { return std::string(info.param.name); });

TEST(CalibrationIo, KittiOdometryCalibWithoutR0) {
  TempDir dir;
  const std::string path = WriteText(
      dir.File("calib.txt"), "P0: 700 0 600 0 0 700 170 0 0 0 1 0\n" + kP2 +
                                 "Tr: 0 -1 0 0 0 0 -1 -0.08 1 0 0 -0.27\n");
  auto c = ReadKittiCalibration(path, 0);
  ASSERT_TRUE(c.ok()) << c.message();
  EXPECT_FALSE(c->kitti->has_R0_rect);
  // P0 has no offset: camera_from_lidar is Tr itself.
  EXPECT_LT((c->camera_from_lidar.Matrix3x4() - c->kitti->Tr_velo_to_cam).cwiseAbs().maxCoeff(), 1e-15);
  auto bad_index = ReadKittiCalibration(path, 4);
  ASSERT_FALSE(bad_index.ok());
  EXPECT_THAT(bad_index.message(), HasSubstr("camera index 4 out of range"));
}

TEST(CalibrationIo, KittiToYamlKeepsProjection) {
  TempDir dir;
  auto c = ReadKittiCalibration(RealDataPath("kitti_object/calib/000002.txt"), 2, 1242, 375);
  ASSERT_TRUE(c.ok()) << c.message();
  const std::string path = dir.File("calib.yaml");
  ASSERT_TRUE(WriteCalibrationYaml(path, *c).ok());
  auto back = ReadCalibration(path);
  ASSERT_TRUE(back.ok()) << back.message();
  EXPECT_THAT(back->camera_from_lidar, PoseNear(c->camera_from_lidar, 1e-9, 1e-12));
  EXPECT_DOUBLE_EQ(back->camera.fx, c->camera.fx);
  // A KITTI file read without size cannot be written (the YAML needs one).
  auto no_size = ReadKittiCalibration(RealDataPath("kitti_object/calib/000002.txt"));
  ASSERT_TRUE(no_size.ok());
  const Status st = WriteCalibrationYaml(dir.File("no_size.yaml"), *no_size);
  EXPECT_FALSE(st.ok());
  EXPECT_THAT(st.message(), HasSubstr("image size must be positive"));
}

}  // namespace
}  // namespace camloc::io
