// A camera–LiDAR rig's calibration in any of the formats camloc reads and writes:
//
//  * camloc `calib.yaml` and KITTI `calib.txt`: through core/io/calibration_io.h;
//  * OpenCalib JSON (PJLab-ADG/SensorsCalibration): a pair of files in one folder,
//      <camera>-intrinsic.json              {"<camera>-intrinsic": {"sensor_name": <camera>,
//                                            "target_sensor_name": <camera>, "device_type": "camera",
//                                            "param_type": "intrinsic", "param": {"img_dist_w": W,
//                                            "img_dist_h": H, "cam_K": {"rows": 3, "cols": 3,
//                                            "type": 6, "continuous": true, "data": [[fx,0,cx],[0,fy,cy],[0,0,1]]},
//                                            "cam_dist": {"rows": 1, "cols": 4|5, ..., "data": [[k1,k2,p1,p2(,k3)]]}}}}
//      <lidar>-to-<camera>-extrinsic.json   {"<lidar>-to-<camera>-extrinsic": {"sensor_name": <lidar>,
//                                            "target_sensor_name": <camera>, "device_type": "relational",
//                                            "param_type": "extrinsic", "param": {"time_lag": 0,
//                                            "sensor_calib": {"rows": 4, "cols": 4, "type": 6,
//                                            "continuous": true, "data": [[4 values] x 4]}}}}
//    "A-to-B" sensor_calib maps points of sensor A into the frame of B (B_from_A), so for a
//    lidar-to-camera file it is camera_from_lidar; a camera-to-lidar file is inverted.
//
// Frames: camera_from_lidar maps LiDAR points (metres) into the OpenCV camera frame
// (x right, y down, z forward), as everywhere in camloc.
#pragma once

#include <string>
#include <vector>

#include "core/base/status.h"
#include "core/geometry/camera.h"
#include "core/geometry/pose.h"
#include "core/io/calibration_io.h"

namespace camloc::calib {

enum class CalibFormat { kCamlocYaml, kKitti, kOpenCalib };

const char* ToString(CalibFormat format);  // "yaml", "kitti", "opencalib"
Result<CalibFormat> ParseCalibFormat(const std::string& name);
// By the name of a path to write: .yaml/.yml -> yaml, .json -> opencalib, otherwise kitti.
CalibFormat FormatForPath(const std::string& path);

struct RigCalibration {
  // Camera intrinsics (size_known false when the file has no image size, e.g. KITTI),
  // camera_from_lidar, and KITTI's raw matrices when read from a KITTI file.
  io::Calibration calib;
  CalibFormat format = CalibFormat::kCamlocYaml;  // the format it was read in
  // Sensor names for OpenCalib files (kept from an OpenCalib input).
  std::string camera_name = "center_camera";
  std::string lidar_name = "top_center_lidar";
  std::vector<std::string> files;  // the files it was read from

  const PinholeCamera& camera() const { return calib.camera; }
  const Pose& camera_from_lidar() const { return calib.camera_from_lidar; }
};

// Reads a calibration, recognising the format by name and content:
//   * a directory, or a *.json file: OpenCalib (the intrinsic file and its extrinsic are
//     found in the same folder: given one, the other is looked up by the sensor names);
//   * .yaml/.yml or a file starting with "%YAML": camloc YAML;
//   * otherwise KITTI calib.txt (camera `kitti_camera`, 0..3; image size unknown).
Result<RigCalibration> ReadRigCalibration(const std::string& path, int kitti_camera = 2);
// OpenCalib from an explicit pair of files.
Result<RigCalibration> ReadOpenCalib(const std::string& intrinsic_json, const std::string& extrinsic_json);

// Writes `rig` as `format` (atomic, one temporary and rename per file):
//   * yaml: `path` is the calib.yaml; needs a known image size;
//   * kitti: `path` is the calib.txt. A rig read from KITTI keeps its P0..P3, R0_rect and
//     Tr_imu_to_velo; P<cam> gets the current intrinsics with the same camera offset
//     K^-1 P[:,3], and Tr_velo_to_cam is solved so that reading the file back gives the
//     current camera_from_lidar (the original Tr is kept verbatim when unchanged). Other
//     rigs are written with P0..P3 = [K | 0], R0_rect = I, Tr_velo_to_cam = camera_from_lidar.
//     Distortion cannot be stored and is refused when non-zero;
//   * opencalib: `path` is the intrinsic file "<camera>-intrinsic.json" (its name sets the
//     camera's name; or a directory, which gets <camera_name>-intrinsic.json); the extrinsic <lidar>-to-<camera>-extrinsic.json is written
//     beside it. `written` (optional) receives the paths.
Status WriteRigCalibration(const std::string& path, const RigCalibration& rig, CalibFormat format,
                           std::vector<std::string>* written = nullptr);

// Does an image of image_width x image_height belong to this calibration? Errors say how
// they disagree:
//   * the calibration has a size and it differs (a resized or cropped image, or the wrong
//     camera): "calibration <file> is for 1242x375 images, <image> is 1224x370";
//   * the principal point lies outside the image;
//   * the size is unknown (KITTI) and the principal point is far (> 20% of the size) from
//     the image centre, which the intrinsics of a different image size would give.
// `image_name` names the image in the message.
Status CheckImageSize(const RigCalibration& rig, int image_width, int image_height,
                      const std::string& image_name = "the image");
// CheckImageSize, then sets the size when it was unknown.
Status ApplyImageSize(RigCalibration* rig, int image_width, int image_height,
                      const std::string& image_name = "the image");

}  // namespace camloc::calib
