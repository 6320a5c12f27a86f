// A time-stamped sequence of poses (world_from_body unless the owner says otherwise).
#pragma once

#include <vector>

#include "core/base/status.h"
#include "core/geometry/pose.h"

namespace camloc {

struct Trajectory {
  std::vector<double> stamps;  // seconds, strictly increasing when has_stamps
  std::vector<Pose> poses;
  bool has_stamps = true;      // false for KITTI files without a times file

  size_t size() const { return poses.size(); }
  bool empty() const { return poses.empty(); }
  void Add(double t, const Pose& p) { stamps.push_back(t); poses.push_back(p); }

  // Pose at time t: slerp + lerp between the two neighbouring samples. Fails outside
  // [front, back] or when there are no stamps.
  Result<Pose> At(double t) const;
  // Stamps increasing, sizes match, poses finite.
  Status Check() const;
  double Duration() const { return stamps.size() < 2 ? 0.0 : stamps.back() - stamps.front(); }
  // Sum of distances between consecutive positions (metres).
  double PathLength() const;
};

}  // namespace camloc
