#include "core/calib/calib_formats.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <filesystem>
#include <fstream>

#include "core/calib/extrinsic_editor.h"
#include "core/io/io_util.h"
#include "tests/testing/testing.h"

namespace camloc::calib {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing::PoseNear;
using testing::RealDataPath;

void WriteText(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

std::string Slurp(const std::string& path) {
  std::string s;
  EXPECT_TRUE(io::internal::ReadFileToString(path, &s).ok()) << path;
  return s;
}

class CalibFormatsTest : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = testing::MakeTempDir("camloc-calib"); }
  void TearDown() override { fs::remove_all(dir_); }
  std::string dir_;
};

void ExpectSameCamera(const PinholeCamera& a, const PinholeCamera& b, double tol = 1e-9) {
  EXPECT_NEAR(a.fx, b.fx, tol);
  EXPECT_NEAR(a.fy, b.fy, tol);
  EXPECT_NEAR(a.cx, b.cx, tol);
  EXPECT_NEAR(a.cy, b.cy, tol);
  EXPECT_NEAR(a.distortion.k1, b.distortion.k1, tol);
  EXPECT_NEAR(a.distortion.k2, b.distortion.k2, tol);
  EXPECT_NEAR(a.distortion.p1, b.distortion.p1, tol);
  EXPECT_NEAR(a.distortion.p2, b.distortion.p2, tol);
  EXPECT_NEAR(a.distortion.k3, b.distortion.k3, tol);
}

TEST_F(CalibFormatsTest, KittiRoundTripKeepsP2TranslationAndProjection) {
  const std::string src = RealDataPath("kitti_object/calib/000001.txt");
  auto rig = ReadRigCalibration(src);
  ASSERT_TRUE(rig.ok()) << rig.message();
  EXPECT_EQ(rig->format, CalibFormat::kKitti);
  ASSERT_TRUE(rig->calib.kitti.has_value());
  const auto& k = *rig->calib.kitti;
  // P2's fourth column is a real offset of camera 2 from camera 0 (about 6 cm along x).
  const Eigen::Vector3d offset = k.P[2].leftCols<3>().inverse() * k.P[2].col(3);
  EXPECT_GT(offset.norm(), 0.03);

  const std::string out = dir_ + "/calib.txt";
  ASSERT_TRUE(WriteRigCalibration(out, *rig, CalibFormat::kKitti).ok());
  auto back = ReadRigCalibration(out);
  ASSERT_TRUE(back.ok()) << back.message();
  ExpectSameCamera(back->camera(), rig->camera());
  EXPECT_THAT(back->camera_from_lidar(), PoseNear(rig->camera_from_lidar(), 1e-9, 1e-9));
  ASSERT_TRUE(back->calib.kitti.has_value());
  const auto& kb = *back->calib.kitti;
  for (int i = 0; i < 4; ++i) EXPECT_LT((kb.P[i] - k.P[i]).cwiseAbs().maxCoeff(), 1e-9) << "P" << i;
  EXPECT_LT((kb.Tr_velo_to_cam - k.Tr_velo_to_cam).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((kb.R0_rect - k.R0_rect).cwiseAbs().maxCoeff(), 1e-12);
  ASSERT_TRUE(kb.Tr_imu_to_velo.has_value());
  // KITTI's own projection formula gives the same matrix.
  const Eigen::Matrix<double, 3, 4> P0 = k.ProjectionFromVelodyne(), P1 = kb.ProjectionFromVelodyne();
  EXPECT_LT((P1 - P0).cwiseAbs().maxCoeff() / P0.cwiseAbs().maxCoeff(), 1e-12);
}

TEST_F(CalibFormatsTest, KittiEditedExtrinsicIsSolvedIntoTr) {
  auto rig = ReadRigCalibration(RealDataPath("kitti_object/calib/000002.txt"));
  ASSERT_TRUE(rig.ok()) << rig.message();
  RigCalibration edited = *rig;
  Correction c;
  c.values << 0.03, -0.02, 0.05, 0.4, -0.7, 1.1;
  edited.calib.camera_from_lidar = ApplyCorrection(rig->camera_from_lidar(), c);
  const std::string out = dir_ + "/edited.txt";
  ASSERT_TRUE(WriteRigCalibration(out, edited, CalibFormat::kKitti).ok());
  auto back = ReadRigCalibration(out);
  ASSERT_TRUE(back.ok()) << back.message();
  EXPECT_THAT(back->camera_from_lidar(), PoseNear(edited.camera_from_lidar(), 1e-8, 1e-9));
  // P2 (and its camera offset) unchanged; only Tr_velo_to_cam carries the edit.
  EXPECT_LT((back->calib.kitti->P[2] - rig->calib.kitti->P[2]).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_GT((back->calib.kitti->Tr_velo_to_cam - rig->calib.kitti->Tr_velo_to_cam).cwiseAbs().maxCoeff(), 1e-3);
}

TEST_F(CalibFormatsTest, YamlRoundTripAndKittiToYaml) {
  auto rig = ReadRigCalibration(RealDataPath("kitti_object/calib/000000.txt"));
  ASSERT_TRUE(rig.ok());
  // No image size in a KITTI file: YAML refuses until it is known.
  const std::string yaml = dir_ + "/calib.yaml";
  const Status no_size = WriteRigCalibration(yaml, *rig, CalibFormat::kCamlocYaml);
  EXPECT_FALSE(no_size.ok());
  EXPECT_THAT(no_size.message(), HasSubstr("image size is unknown"));
  ASSERT_TRUE(ApplyImageSize(&*rig, 1224, 370, "000000.png").ok());
  ASSERT_TRUE(WriteRigCalibration(yaml, *rig, FormatForPath(yaml)).ok());
  auto back = ReadRigCalibration(yaml);
  ASSERT_TRUE(back.ok()) << back.message();
  EXPECT_EQ(back->format, CalibFormat::kCamlocYaml);
  EXPECT_EQ(back->camera().width, 1224);
  EXPECT_EQ(back->camera().height, 370);
  ExpectSameCamera(back->camera(), rig->camera(), 1e-9);
  EXPECT_THAT(back->camera_from_lidar(), PoseNear(rig->camera_from_lidar(), 1e-9, 1e-12));
  // YAML -> KITTI -> YAML: no raw KITTI matrices, so P = [K | 0] and Tr = camera_from_lidar.
  const std::string txt = dir_ + "/from_yaml.txt";
  ASSERT_TRUE(WriteRigCalibration(txt, *back, CalibFormat::kKitti).ok());
  auto k2 = ReadRigCalibration(txt);
  ASSERT_TRUE(k2.ok()) << k2.message();
  EXPECT_THAT(k2->camera_from_lidar(), PoseNear(rig->camera_from_lidar(), 1e-9, 1e-10));
  EXPECT_NEAR(k2->calib.kitti->P[2](0, 3), 0.0, 0.0);
}

// The layout of PJLab-ADG/SensorsCalibration's lidar2camera sample files.
const char* kOpenCalibIntrinsic = R"({
    "center_camera-intrinsic": {
        "sensor_name": "center_camera",
        "target_sensor_name": "center_camera",
        "device_type": "camera",
        "param_type": "intrinsic",
        "param": {
            "img_dist_w": 1920,
            "img_dist_h": 1080,
            "cam_K": {"rows": 3, "cols": 3, "type": 6, "continuous": true,
                      "data": [[2109.75, 0, 949.828], [0, 2071.72, 576.237], [0, 0, 1]]},
            "cam_dist": {"rows": 1, "cols": 4, "type": 6, "continuous": true,
                         "data": [[-0.10814499855041504, 0.1386680006980896, -0.0037975700106471777, -0.004841269925236702]]}
        }
    }
})";
const char* kOpenCalibExtrinsic = R"({
    "top_center_lidar-to-center_camera-extrinsic": {
        "sensor_name": "top_center_lidar",
        "target_sensor_name": "center_camera",
        "device_type": "relational",
        "param_type": "extrinsic",
        "param": {
            "time_lag": 0,
            "sensor_calib": {"rows": 4, "cols": 4, "type": 6, "continuous": true,
                             "data": [[0.0125908, -0.999895, -0.00713773, -0.0322306],
                                      [0.0119283, 0.00728786, -0.999902, -0.352079],
                                      [0.99985, 0.0125045, 0.0120187, -0.574468],
                                      [0, 0, 0, 1]]}
        }
    }
})";

TEST_F(CalibFormatsTest, OpenCalibReadsTheToolkitsLayout) {
  WriteText(dir_ + "/center_camera-intrinsic.json", kOpenCalibIntrinsic);
  WriteText(dir_ + "/top_center_lidar-to-center_camera-extrinsic.json", kOpenCalibExtrinsic);
  // By folder, by intrinsic file, by extrinsic file: the same pair.
  for (const std::string& p : {dir_, dir_ + "/center_camera-intrinsic.json",
                               dir_ + "/top_center_lidar-to-center_camera-extrinsic.json"}) {
    auto rig = ReadRigCalibration(p);
    ASSERT_TRUE(rig.ok()) << p << ": " << rig.message();
    EXPECT_EQ(rig->format, CalibFormat::kOpenCalib);
    EXPECT_EQ(rig->camera_name, "center_camera");
    EXPECT_EQ(rig->lidar_name, "top_center_lidar");
    EXPECT_DOUBLE_EQ(rig->camera().fx, 2109.75);
    EXPECT_DOUBLE_EQ(rig->camera().cy, 576.237);
    EXPECT_EQ(rig->camera().width, 1920);
    EXPECT_TRUE(rig->calib.size_known);
    EXPECT_DOUBLE_EQ(rig->camera().distortion.p2, -0.004841269925236702);
    EXPECT_DOUBLE_EQ(rig->camera().distortion.k3, 0.0);
    // sensor_calib maps LiDAR points into the camera: LiDAR x (forward) lands on camera z.
    const Eigen::Vector3d fwd = rig->camera_from_lidar() * Eigen::Vector3d(10, 0, 0);
    EXPECT_GT(fwd.z(), 9.0);
    EXPECT_NEAR(rig->camera_from_lidar().translation().y(), -0.352079, 1e-12);
  }
}

TEST_F(CalibFormatsTest, OpenCalibRoundTrip) {
  WriteText(dir_ + "/center_camera-intrinsic.json", kOpenCalibIntrinsic);
  WriteText(dir_ + "/top_center_lidar-to-center_camera-extrinsic.json", kOpenCalibExtrinsic);
  auto rig = ReadRigCalibration(dir_);
  ASSERT_TRUE(rig.ok()) << rig.message();
  const std::string out = dir_ + "/out";
  fs::create_directory(out);
  std::vector<std::string> written;
  ASSERT_TRUE(WriteRigCalibration(out, *rig, CalibFormat::kOpenCalib, &written).ok());
  ASSERT_EQ(written.size(), 2u);
  EXPECT_EQ(fs::path(written[0]).filename(), "center_camera-intrinsic.json");
  EXPECT_EQ(fs::path(written[1]).filename(), "top_center_lidar-to-center_camera-extrinsic.json");
  auto back = ReadRigCalibration(out);
  ASSERT_TRUE(back.ok()) << back.message();
  ExpectSameCamera(back->camera(), rig->camera(), 0.0);
  EXPECT_EQ(back->camera().width, 1920);
  EXPECT_THAT(back->camera_from_lidar(), PoseNear(rig->camera_from_lidar(), 1e-9, 1e-12));
  // The written files keep the toolkit's keys.
  const std::string text = Slurp(written[1]);
  EXPECT_THAT(text, HasSubstr("\"top_center_lidar-to-center_camera-extrinsic\""));
  EXPECT_THAT(text, HasSubstr("\"sensor_calib\""));
  EXPECT_THAT(text, HasSubstr("\"device_type\": \"relational\""));
  EXPECT_THAT(Slurp(written[0]), HasSubstr("\"cam_K\""));

  // KITTI -> OpenCalib -> KITTI keeps the extrinsic.
  auto kitti = ReadRigCalibration(RealDataPath("kitti_object/calib/000001.txt"));
  ASSERT_TRUE(kitti.ok());
  const std::string out2 = dir_ + "/front-intrinsic.json";
  kitti->camera_name = "front";
  kitti->lidar_name = "velodyne";
  ASSERT_TRUE(WriteRigCalibration(out2, *kitti, FormatForPath(out2)).ok());
  EXPECT_TRUE(fs::exists(dir_ + "/velodyne-to-front-extrinsic.json"));
  auto k2 = ReadRigCalibration(out2);
  ASSERT_TRUE(k2.ok()) << k2.message();
  EXPECT_FALSE(k2->calib.size_known);  // KITTI had none, so none was written
  ExpectSameCamera(k2->camera(), kitti->camera(), 0.0);
  EXPECT_THAT(k2->camera_from_lidar(), PoseNear(kitti->camera_from_lidar(), 1e-9, 1e-12));
}

TEST_F(CalibFormatsTest, OpenCalibCameraToLidarIsInverted) {
  WriteText(dir_ + "/center_camera-intrinsic.json", kOpenCalibIntrinsic);
  auto ref = [&] {
    WriteText(dir_ + "/x.json", kOpenCalibExtrinsic);
    auto r = ReadOpenCalib(dir_ + "/center_camera-intrinsic.json", dir_ + "/x.json");
    EXPECT_TRUE(r.ok()) << r.message();
    return r->camera_from_lidar();
  }();
  const Eigen::Matrix4d inv = ref.Inverse().Matrix();
  std::ostringstream m;
  m.precision(17);
  m << "[";
  for (int r = 0; r < 4; ++r) m << (r ? "," : "") << "[" << inv(r, 0) << "," << inv(r, 1) << "," << inv(r, 2) << "," << inv(r, 3) << "]";
  m << "]";
  WriteText(dir_ + "/center_camera-to-top_center_lidar-extrinsic.json",
            "{\"center_camera-to-top_center_lidar-extrinsic\": {\"sensor_name\": \"center_camera\", "
            "\"target_sensor_name\": \"top_center_lidar\", \"param_type\": \"extrinsic\", \"param\": "
            "{\"sensor_calib\": {\"rows\": 4, \"cols\": 4, \"data\": " + m.str() + "}}}}");
  auto rig = ReadOpenCalib(dir_ + "/center_camera-intrinsic.json", dir_ + "/center_camera-to-top_center_lidar-extrinsic.json");
  ASSERT_TRUE(rig.ok()) << rig.message();
  EXPECT_EQ(rig->lidar_name, "top_center_lidar");
  EXPECT_THAT(rig->camera_from_lidar(), PoseNear(ref, 1e-9, 1e-12));
}

TEST_F(CalibFormatsTest, OpenCalibErrorsNameFileAndField) {
  WriteText(dir_ + "/cam-intrinsic.json", "{\"cam-intrinsic\": {\"sensor_name\": \"cam\", \"param\": {\"cam_K\": ");
  auto r = ReadRigCalibration(dir_ + "/cam-intrinsic.json");
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.message(), HasSubstr("cam-intrinsic.json: not valid JSON at byte"));

  WriteText(dir_ + "/cam-intrinsic.json",
            "{\"cam-intrinsic\": {\"sensor_name\": \"cam\", \"param\": {\"cam_K\": {\"data\": [[1, 0, 2], [0, 1, 2]]}}}}");
  r = ReadRigCalibration(dir_ + "/cam-intrinsic.json");
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.message(), HasSubstr("/param/cam_K is 2x3, expected 3x3"));

  WriteText(dir_ + "/cam-intrinsic.json",
            "{\"cam-intrinsic\": {\"sensor_name\": \"cam\", \"param\": {\"cam_K\": {\"data\": [[100, 0, 50], [0, 100, 40], [0, 0, 1]]}}}}");
  r = ReadRigCalibration(dir_ + "/cam-intrinsic.json");
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.message(), HasSubstr("no OpenCalib extrinsic for camera 'cam'"));

  WriteText(dir_ + "/lidar-to-cam-extrinsic.json",
            "{\"lidar-to-cam-extrinsic\": {\"sensor_name\": \"lidar\", \"target_sensor_name\": \"cam\", "
            "\"param\": {\"sensor_calib\": {\"data\": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]]}}}}");
  r = ReadRigCalibration(dir_ + "/cam-intrinsic.json");
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.message(), HasSubstr("/param/sensor_calib is 3x4, expected 4x4"));

  WriteText(dir_ + "/lidar-to-cam-extrinsic.json",
            "{\"lidar-to-cam-extrinsic\": {\"sensor_name\": \"lidar\", \"target_sensor_name\": \"cam\", "
            "\"param\": {\"sensor_calib\": {\"data\": [[2, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]}}}}");
  r = ReadRigCalibration(dir_);
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.message(), HasSubstr("not a rotation"));
}

TEST_F(CalibFormatsTest, ImageSizeMismatchIsReported) {
  // A 1242x375 calibration and a 1224x370 image.
  auto rig = ReadRigCalibration(RealDataPath("kitti_object/calib/000001.txt"));
  ASSERT_TRUE(rig.ok());
  ASSERT_TRUE(ApplyImageSize(&*rig, 1242, 375, "000001.png").ok());
  const std::string yaml = dir_ + "/calib.yaml";
  ASSERT_TRUE(WriteRigCalibration(yaml, *rig, CalibFormat::kCamlocYaml).ok());
  auto y = ReadRigCalibration(yaml);
  ASSERT_TRUE(y.ok());
  Status st = CheckImageSize(*y, 1224, 370, "000000.png");
  ASSERT_FALSE(st.ok());
  EXPECT_THAT(st.message(), HasSubstr("is for 1242x375 images, 000000.png is 1224x370"));
  EXPECT_THAT(st.message(), HasSubstr(yaml));
  EXPECT_TRUE(CheckImageSize(*y, 1242, 375).ok());
  // The same intrinsics on a half-size image: principal point outside.
  auto k = ReadRigCalibration(RealDataPath("kitti_object/calib/000001.txt"));
  st = CheckImageSize(*k, 621, 187, "half.png");
  ASSERT_FALSE(st.ok());
  EXPECT_THAT(st.message(), HasSubstr("principal point"));
  // Unknown size: a size whose centre is far from the principal point is suspicious.
  st = CheckImageSize(*k, 800, 375, "other.png");
  ASSERT_FALSE(st.ok());
  EXPECT_THAT(st.message(), HasSubstr("far from the centre"));
  // KITTI's two real sizes both fit.
  EXPECT_TRUE(CheckImageSize(*k, 1224, 370).ok());
  EXPECT_TRUE(ApplyImageSize(&*k, 1242, 375).ok());
  EXPECT_TRUE(k->calib.size_known);
  EXPECT_EQ(k->camera().width, 1242);
}

TEST_F(CalibFormatsTest, DistortionCannotGoToKitti) {
  WriteText(dir_ + "/center_camera-intrinsic.json", kOpenCalibIntrinsic);
  WriteText(dir_ + "/top_center_lidar-to-center_camera-extrinsic.json", kOpenCalibExtrinsic);
  auto rig = ReadRigCalibration(dir_);
  ASSERT_TRUE(rig.ok());
  const Status st = WriteRigCalibration(dir_ + "/k.txt", *rig, CalibFormat::kKitti);
  ASSERT_FALSE(st.ok());
  EXPECT_THAT(st.message(), HasSubstr("distortion"));
  EXPECT_FALSE(fs::exists(dir_ + "/k.txt"));
}

TEST(CalibFormats, FormatNames) {
  EXPECT_EQ(FormatForPath("a/calib.yaml"), CalibFormat::kCamlocYaml);
  EXPECT_EQ(FormatForPath("a/x-intrinsic.json"), CalibFormat::kOpenCalib);
  EXPECT_EQ(FormatForPath("a/calib.txt"), CalibFormat::kKitti);
  for (auto f : {CalibFormat::kCamlocYaml, CalibFormat::kKitti, CalibFormat::kOpenCalib})
    EXPECT_EQ(*ParseCalibFormat(ToString(f)), f);
  EXPECT_FALSE(ParseCalibFormat("xml").ok());
}

}  // namespace
}  // namespace camloc::calib
