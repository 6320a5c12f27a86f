#include "core/geometry/perturb.h"

#include <sstream>

namespace camloc {

PerturbationRange PerturbationRange::Symmetric(double t_m, double r_deg) {
  PerturbationRange r;
  r.trans_min_m = Eigen::Vector3d::Constant(-t_m);
  r.trans_max_m = Eigen::Vector3d::Constant(t_m);
  r.rot_min_deg = Eigen::Vector3d::Constant(-r_deg);
  r.rot_max_deg = Eigen::Vector3d::Constant(r_deg);
  return r;
}

PerturbationRange PerturbationRange::Cmrnet() {
  PerturbationRange r = Symmetric(2.0, 10.0);
  r.trans_min_m.z() = -2.0;
  r.trans_max_m.z() = 1.0;
  return r;
}

Status PerturbationRange::Check() const {
  if (!(trans_min_m.allFinite() && trans_max_m.allFinite() && rot_min_deg.allFinite() &&
        rot_max_deg.allFinite()))
    return Status::Error("perturbation range: values must be finite");
  for (int i = 0; i < 3; ++i) {
    if (trans_min_m[i] > trans_max_m[i] || rot_min_deg[i] > rot_max_deg[i]) {
      std::ostringstream s;
      s << "perturbation range: min > max on axis " << i;
      return Status::Error(s.str());
    }
  }
  return Status::Ok();
}

double PoseSampler::Uniform(double lo, double hi) {
  const double u = static_cast<double>(rng_() >> 11) * (1.0 / 9007199254740992.0);  // [0, 1)
  return lo + (hi - lo) * u;
}

Pose PoseSampler::SampleDelta(const PerturbationRange& r) {
  Eigen::Vector3d t, rpy;
  for (int i = 0; i < 3; ++i) t[i] = Uniform(r.trans_min_m[i], r.trans_max_m[i]);
  for (int i = 0; i < 3; ++i) rpy[i] = DegToRad(Uniform(r.rot_min_deg[i], r.rot_max_deg[i]));
  return Pose::FromRollPitchYaw(rpy[0], rpy[1], rpy[2], t);
}

}  // namespace camloc
