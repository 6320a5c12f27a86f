// Camera calibration files.
//
//  * camloc `calib.yaml` (what OpenCV's FileStorage writes, with the ROS camera_info fields;
//    read by camloc's own YAML reader, core/io/yaml_reader.h, never by OpenCV's parser):
//      image_width, image_height            int, pixels
//      camera_matrix                        3x3 K (!!opencv-matrix)
//      distortion_coefficients              1x5 k1 k2 p1 p2 k3 (optional, zeros if absent)
//      camera_from_lidar                    4x4 (optional; identity if absent)
//      camera_from_vehicle                  4x4 (optional; sequences of the simulator)
//  * KITTI `calib.txt`: lines "P0: 12 values" ... "P3:", "R0_rect: 9", "Tr_velo_to_cam: 12"
//    (also "R_rect"/"Tr_velo_cam" spellings). Camera 2 (left colour) by default:
//    intrinsics K from P2, and camera_from_lidar = [I | K^-1 P2[:,3]] * R0_rect *
//    Tr_velo_to_cam, so that K * camera_from_lidar == P2 * R0_rect * Tr_velo_to_cam.
//    The file holds no image size: the caller passes it (0 = unknown, size_known false).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>

#include "core/base/status.h"
#include "core/geometry/camera.h"
#include "core/geometry/pose.h"

namespace camloc::io {

struct Calibration {
  PinholeCamera camera;
  Pose camera_from_lidar;                   // identity when the file has none
  std::optional<Pose> camera_from_vehicle;  // camloc sequences
  bool size_known = true;                   // false: KITTI file read without a size
  std::string format;                       // "camloc-yaml" or "kitti"

  // KITTI's raw matrices, kept for exact reproduction of its projection formula.
  struct Kitti {
    Eigen::Matrix<double, 3, 4> P[4] = {
        Eigen::Matrix<double, 3, 4>::Zero(), Eigen::Matrix<double, 3, 4>::Zero(),
        Eigen::Matrix<double, 3, 4>::Zero(), Eigen::Matrix<double, 3, 4>::Zero()};  // zero if absent
    Eigen::Matrix3d R0_rect = Eigen::Matrix3d::Identity();
    Eigen::Matrix<double, 3, 4> Tr_velo_to_cam = Eigen::Matrix<double, 3, 4>::Zero();
    int camera_index = 2;
    bool has_R0_rect = false;  // false: odometry calib.txt (P0-P3, Tr), identity used
    std::optional<Eigen::Matrix<double, 3, 4>> Tr_imu_to_velo;  // object/raw files only
    // [I | K^-1 P[i][:,3]] * R0_rect * Tr_velo_to_cam as computed from the file, before the
    // rotation part is made orthonormal for camera_from_lidar. K * this == the projection
    // below to rounding; camera_from_lidar differs from it by the files' 7-digit rounding
    // of R0_rect and Tr (|sigma_i - 1| of the 3x3 block, about 1e-6).
    Eigen::Matrix<double, 3, 4> camera_from_velodyne_exact = Eigen::Matrix<double, 3, 4>::Zero();
    // P[camera_index] * R0_rect * Tr_velo_to_cam (R0_rect and Tr padded to 4x4): KITTI's own
    // projection matrix from velodyne points to homogeneous pixels.
    Eigen::Matrix<double, 3, 4> ProjectionFromVelodyne() const;
  };
  std::optional<Kitti> kitti;
};

// By extension and content: .yaml/.yml -> camloc YAML, otherwise a KITTI calib.txt.
// width/height apply to KITTI files only.
Result<Calibration> ReadCalibration(const std::string& path, int width = 0, int height = 0);
Result<Calibration> ReadCalibrationYaml(const std::string& path);
Result<Calibration> ReadKittiCalibration(const std::string& path, int camera_index = 2,
                                         int width = 0, int height = 0);
// Writes camloc YAML (atomic). Doubles keep 16 significant digits.
Status WriteCalibrationYaml(const std::string& path, const Calibration& calib);

}  // namespace camloc::io
