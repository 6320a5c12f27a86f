// Seeded, reproducible pose perturbations (the guesses P_d of the method).
//
// A perturbation is drawn uniformly per axis: translation (x, y, z) in metres and rotation
// (roll, pitch, yaw, see pose.h) in degrees, each within its own [min, max]. It is applied
// in the frame of the pose it perturbs: for a world_from_camera pose P_i the guess is
// P_d = P_i * delta, so the label of the method is P_d^-1 * P_i = delta^-1.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <random>

#include "core/base/status.h"
#include "core/geometry/pose.h"

namespace camloc {

struct PerturbationRange {
  Eigen::Vector3d trans_min_m{0, 0, 0}, trans_max_m{0, 0, 0};
  Eigen::Vector3d rot_min_deg{0, 0, 0}, rot_max_deg{0, 0, 0};  // roll, pitch, yaw

  // +-t metres on every axis, +-r degrees on every angle.
  static PerturbationRange Symmetric(double t_m, double r_deg);
  // EnforceNet's training and evaluation range: +-0.5 m, +-5 deg.
  static PerturbationRange Paper() { return Symmetric(0.5, 5.0); }
  // CMRNet's protocol: x, y in +-2 m, z in [-2, 1] m, +-10 deg per angle.
  static PerturbationRange Cmrnet();

  Status Check() const;  // min <= max, finite
};

class PoseSampler {
 public:
  explicit PoseSampler(uint64_t seed) : rng_(seed) {}

  // A random delta within `range` (translation and rotation independent and uniform).
  Pose SampleDelta(const PerturbationRange& range);
  // pose * SampleDelta(range).
  Pose Perturb(const Pose& pose, const PerturbationRange& range) { return pose * SampleDelta(range); }

  // Uniform in [lo, hi), identical on every platform for the same seed (std's
  // distributions are implementation-defined, so they are not used).
  double Uniform(double lo, double hi);

 private:
  std::mt19937_64 rng_;
};

}  // namespace camloc
