// Rigid transforms in 3-D (SE(3)), in double precision.
//
// Naming: a pose that maps coordinates of frame b into frame a is called `a_from_b`
// (p_a = a_from_b * p_b). Chains read right to left: a_from_c = a_from_b * b_from_c.
// A pose is the identity by default.
//
// Rotation conventions, written once for all of camloc:
//  * quaternions are Hamilton, stored (x, y, z, w) in files (TUM order), unit length;
//  * a rotation vector is axis * angle (radians), the so(3) logarithm;
//  * roll, pitch, yaw (radians) are rotations about the x, y and z axes of the frame in
//    question, composed as R = Rz(yaw) * Ry(pitch) * Rx(roll) (intrinsic z-y'-x'').
//    Pitch is in [-pi/2, pi/2]; at |pitch| = pi/2 roll is set to 0.
//  * the se(3) tangent vector is xi = [rho; phi]: rho (3, metres) the translation part
//    of the Lie algebra, phi (3, radians) the rotation vector.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace camloc {

using Vector6d = Eigen::Matrix<double, 6, 1>;

class Pose {
 public:
  Pose() : q_(Eigen::Quaterniond::Identity()), t_(Eigen::Vector3d::Zero()) {}
  // `q` need not be normalised; it is normalised here.
  Pose(const Eigen::Quaterniond& q, const Eigen::Vector3d& t) : q_(q.normalized()), t_(t) {}
  Pose(const Eigen::Matrix3d& R, const Eigen::Vector3d& t) : q_(Eigen::Quaterniond(R).normalized()), t_(t) {}

  static Pose Identity() { return Pose(); }
  // From a 4x4 or 3x4 homogeneous matrix (rotation part is re-orthonormalised).
  static Pose FromMatrix(const Eigen::Matrix4d& T);
  static Pose FromMatrix3x4(const Eigen::Matrix<double, 3, 4>& T);
  static Pose FromRotationVector(const Eigen::Vector3d& rotvec, const Eigen::Vector3d& t);
  static Pose FromRollPitchYaw(double roll, double pitch, double yaw, const Eigen::Vector3d& t);

  const Eigen::Quaterniond& rotation() const { return q_; }
  const Eigen::Vector3d& translation() const { return t_; }
  void set_rotation(const Eigen::Quaterniond& q) { q_ = q.normalized(); }
  void set_translation(const Eigen::Vector3d& t) { t_ = t; }

  Eigen::Matrix3d RotationMatrix() const { return q_.toRotationMatrix(); }
  Eigen::Matrix4d Matrix() const;
  Eigen::Matrix<double, 3, 4> Matrix3x4() const;
  Eigen::Vector3d RotationVector() const;

  Pose Inverse() const;
  // a_from_b * b_from_c = a_from_c
  Pose operator*(const Pose& b_from_c) const;
  // p_a = a_from_b * p_b
  Eigen::Vector3d operator*(const Eigen::Vector3d& p_b) const { return q_ * p_b + t_; }

  bool IsFinite() const;

 private:
  Eigen::Quaterniond q_;
  Eigen::Vector3d t_;
};

// so(3) and SE(3) exponential and logarithm. LogSO3 returns an angle in [0, pi].
Eigen::Matrix3d ExpSO3(const Eigen::Vector3d& rotvec);
Eigen::Vector3d LogSO3(const Eigen::Matrix3d& R);
Eigen::Matrix3d Hat(const Eigen::Vector3d& v);
Pose ExpSE3(const Vector6d& xi);
Vector6d LogSE3(const Pose& T);

// Conversions (see the conventions above).
Eigen::Quaterniond QuaternionFromRotationVector(const Eigen::Vector3d& rotvec);
Eigen::Vector3d RotationVectorFromQuaternion(const Eigen::Quaterniond& q);
Eigen::Quaterniond QuaternionFromRollPitchYaw(double roll, double pitch, double yaw);
// Returns (roll, pitch, yaw) in radians.
Eigen::Vector3d RollPitchYawFromQuaternion(const Eigen::Quaterniond& q);
Eigen::Vector3d RollPitchYawFromRotationVector(const Eigen::Vector3d& rotvec);

// Geodesic interpolation: slerp on rotation, lerp on translation; s = 0 gives a, 1 gives b.
Pose Interpolate(const Pose& a, const Pose& b, double s);

// Weighted mean of poses close together: translations averaged, rotations by the
// normalised mean of their quaternions (signs aligned with the first's), the chordal L2
// mean for rotations this close. Empty `weights`: all equal. Preconditions: poses not
// empty; weights empty or one per pose, with a positive sum.
Pose MeanPose(const std::vector<Pose>& poses, const std::vector<double>& weights = {});

// Angle of a rotation in radians, in [0, pi].
double RotationAngle(const Eigen::Quaterniond& q);

inline double DegToRad(double d) { return d * 0.017453292519943295; }
inline double RadToDeg(double r) { return r * 57.29577951308232; }

// Error of an estimate against ground truth, expressed in the ground-truth frame:
// delta = gt^-1 * est (for world_from_camera poses, the camera frame of the ground truth).
struct PoseError {
  double trans_m = 0;              // |t_delta|
  double rot_rad = 0;              // angle of R_delta
  Eigen::Vector3d trans_xyz{0, 0, 0};  // t_delta per axis (m, signed)
  Eigen::Vector3d rpy_rad{0, 0, 0};    // roll, pitch, yaw of R_delta (rad, signed)
  double rot_deg() const { return RadToDeg(rot_rad); }
};
PoseError ComputePoseError(const Pose& est, const Pose& gt);

}  // namespace camloc
