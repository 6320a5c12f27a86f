#include "core/geometry/trajectory.h"

#include <algorithm>
#include <sstream>

namespace camloc {

Result<Pose> Trajectory::At(double t) const {
  if (!has_stamps || stamps.empty()) return Result<Pose>::Error("trajectory has no timestamps");
  if (t < stamps.front() || t > stamps.back()) {
    std::ostringstream s;
    s.precision(17);
    s << "time " << t << " is outside the trajectory [" << stamps.front() << ", " << stamps.back() << "]";
    return Result<Pose>::Error(s.str());
  }
  const auto it = std::lower_bound(stamps.begin(), stamps.end(), t);
  const size_t j = static_cast<size_t>(it - stamps.begin());
  if (stamps[j] == t) return poses[j];
  const size_t i = j - 1;
  const double s = (t - stamps[i]) / (stamps[j] - stamps[i]);
  return Interpolate(poses[i], poses[j], s);
}

Status Trajectory::Check() const {
  if (has_stamps && stamps.size() != poses.size())
    return Status::Error("trajectory: " + std::to_string(stamps.size()) + " stamps but " +
                         std::to_string(poses.size()) + " poses");
  for (size_t i = 0; i < poses.size(); ++i) {
    if (!poses[i].IsFinite()) return Status::Error("trajectory: pose " + std::to_string(i) + " is not finite");
    if (has_stamps && i > 0 && !(stamps[i] > stamps[i - 1]))
      return Status::Error("trajectory: timestamps not strictly increasing at pose " + std::to_string(i));
  }
  return Status::Ok();
}

double Trajectory::PathLength() const {
  double len = 0;
  for (size_t i = 1; i < poses.size(); ++i)
    len += (poses[i].translation() - poses[i - 1].translation()).norm();
  return len;
}

}  // namespace camloc
