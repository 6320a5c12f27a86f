#include "core/geometry/pose.h"

#include <algorithm>
#include <cmath>

namespace camloc {

Pose Pose::FromMatrix(const Eigen::Matrix4d& T) {
  return FromMatrix3x4(T.topRows<3>());
}

Pose Pose::FromMatrix3x4(const Eigen::Matrix<double, 3, 4>& T) {
  // Nearest rotation (SVD) so slightly non-orthonormal file values still give a rotation.
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(T.leftCols<3>(), Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d R = svd.matrixU() * svd.matrixV().transpose();
  if (R.determinant() < 0) {
    Eigen::Matrix3d U = svd.matrixU();
    U.col(2) *= -1;
    R = U * svd.matrixV().transpose();
  }
  return Pose(R, T.col(3));
}

Pose Pose::FromRotationVector(const Eigen::Vector3d& rotvec, const Eigen::Vector3d& t) {
  return Pose(QuaternionFromRotationVector(rotvec), t);
}

Pose Pose::FromRollPitchYaw(double roll, double pitch, double yaw, const Eigen::Vector3d& t) {
  return Pose(QuaternionFromRollPitchYaw(roll, pitch, yaw), t);
}

Eigen::Matrix4d Pose::Matrix() const {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = RotationMatrix();
  T.topRightCorner<3, 1>() = t_;
  return T;
}

Eigen::Matrix<double, 3, 4> Pose::Matrix3x4() const { return Matrix().topRows<3>(); }

Eigen::Vector3d Pose::RotationVector() const { return RotationVectorFromQuaternion(q_); }

Pose Pose::Inverse() const {
  const Eigen::Quaterniond qi = q_.conjugate();
  return Pose(qi, -(qi * t_));
}

Pose Pose::operator*(const Pose& b_from_c) const {
  return Pose(q_ * b_from_c.q_, q_ * b_from_c.t_ + t_);
}

bool Pose::IsFinite() const { return q_.coeffs().allFinite() && t_.allFinite(); }

Eigen::Matrix3d Hat(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

Eigen::Quaterniond QuaternionFromRotationVector(const Eigen::Vector3d& rotvec) {
  const double theta = rotvec.norm();
  if (theta < 1e-12) {
    // First-order: q = (1, v/2), normalised.
    return Eigen::Quaterniond(1.0, 0.5 * rotvec.x(), 0.5 * rotvec.y(), 0.5 * rotvec.z()).normalized();
  }
  const Eigen::Vector3d axis = rotvec / theta;
  return Eigen::Quaterniond(Eigen::AngleAxisd(theta, axis));
}

Eigen::Vector3d RotationVectorFromQuaternion(const Eigen::Quaterniond& q_in) {
  Eigen::Quaterniond q = q_in.normalized();
  if (q.w() < 0) q.coeffs() *= -1;  // shortest rotation: angle in [0, pi]
  const Eigen::Vector3d v = q.vec();
  const double s = v.norm();
  if (s < 1e-12) return 2.0 * v;  // small angle
  const double theta = 2.0 * std::atan2(s, q.w());
  return v * (theta / s);
}

Eigen::Matrix3d ExpSO3(const Eigen::Vector3d& rotvec) {
  return QuaternionFromRotationVector(rotvec).toRotationMatrix();
}

Eigen::Vector3d LogSO3(const Eigen::Matrix3d& R) {
  return RotationVectorFromQuaternion(Eigen::Quaterniond(R));
}

namespace {
// Left Jacobian of SO(3) and its inverse.
Eigen::Matrix3d LeftJacobianSO3(const Eigen::Vector3d& phi) {
  const double theta = phi.norm();
  const Eigen::Matrix3d W = Hat(phi);
  if (theta < 1e-6) return Eigen::Matrix3d::Identity() + 0.5 * W + W * W / 6.0;
  const double t2 = theta * theta;
  return Eigen::Matrix3d::Identity() + (1 - std::cos(theta)) / t2 * W +
         (theta - std::sin(theta)) / (t2 * theta) * W * W;
}

Eigen::Matrix3d InverseLeftJacobianSO3(const Eigen::Vector3d& phi) {
  const double theta = phi.norm();
  const Eigen::Matrix3d W = Hat(phi);
  if (theta < 1e-6) return Eigen::Matrix3d::Identity() - 0.5 * W + W * W / 12.0;
  const double half = 0.5 * theta;
  const double cot_half = std::cos(half) / std::sin(half);
  return Eigen::Matrix3d::Identity() - 0.5 * W +
         (1.0 / (theta * theta)) * (1.0 - half * cot_half) * W * W;
}
}  // namespace

Pose ExpSE3(const Vector6d& xi) {
  const Eigen::Vector3d rho = xi.head<3>();
  const Eigen::Vector3d phi = xi.tail<3>();
  return Pose(QuaternionFromRotationVector(phi), LeftJacobianSO3(phi) * rho);
}

Vector6d LogSE3(const Pose& T) {
  const Eigen::Vector3d phi = T.RotationVector();
  Vector6d xi;
  xi.head<3>() = InverseLeftJacobianSO3(phi) * T.translation();
  xi.tail<3>() = phi;
  return xi;
}

Eigen::Quaterniond QuaternionFromRollPitchYaw(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .normalized();
}

Eigen::Vector3d RollPitchYawFromQuaternion(const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d R = q.normalized().toRotationMatrix();
  // R = Rz(y) Ry(p) Rx(r): R(2,0) = -sin p, R(2,1) = cos p sin r, R(2,2) = cos p cos r,
  // R(1,0) = sin y cos p, R(0,0) = cos y cos p.
  const double sp = std::clamp(-R(2, 0), -1.0, 1.0);
  const double pitch = std::asin(sp);
  double roll, yaw;
  if (std::abs(sp) > 1.0 - 1e-12) {
    // Gimbal lock: only yaw -/+ roll is defined; set roll = 0.
    roll = 0.0;
    yaw = std::atan2(-R(0, 1), R(1, 1));
  } else {
    roll = std::atan2(R(2, 1), R(2, 2));
    yaw = std::atan2(R(1, 0), R(0, 0));
  }
  return {roll, pitch, yaw};
}

Eigen::Vector3d RollPitchYawFromRotationVector(const Eigen::Vector3d& rotvec) {
  return RollPitchYawFromQuaternion(QuaternionFromRotationVector(rotvec));
}

Pose Interpolate(const Pose& a, const Pose& b, double s) {
  return Pose(a.rotation().slerp(s, b.rotation()),
              (1.0 - s) * a.translation() + s * b.translation());
}

Pose MeanPose(const std::vector<Pose>& poses, const std::vector<double>& weights) {
  if (poses.empty()) return Pose();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  Eigen::Vector4d q = Eigen::Vector4d::Zero();
  double sum = 0;
  const Eigen::Vector4d q0 = poses[0].rotation().coeffs();
  for (size_t i = 0; i < poses.size(); ++i) {
    const double w = weights.empty() ? 1.0 : weights[i];
    t += w * poses[i].translation();
    Eigen::Vector4d qi = poses[i].rotation().coeffs();
    if (qi.dot(q0) < 0) qi = -qi;
    q += w * qi;
    sum += w;
  }
  Pose out;
  out.set_translation(t / sum);
  out.set_rotation(Eigen::Quaterniond(q(3), q(0), q(1), q(2)));
  return out;
}

double RotationAngle(const Eigen::Quaterniond& q) {
  return RotationVectorFromQuaternion(q).norm();
}

PoseError ComputePoseError(const Pose& est, const Pose& gt) {
  const Pose delta = gt.Inverse() * est;
  PoseError e;
  e.trans_xyz = delta.translation();
  e.trans_m = e.trans_xyz.norm();
  e.rot_rad = RotationAngle(delta.rotation());
  e.rpy_rad = RollPitchYawFromQuaternion(delta.rotation());
  return e;
}

}  // namespace camloc
