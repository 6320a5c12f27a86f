// Driving paths through a garage: the LiDAR survey route (every aisle) and the camera
// trajectories (random smooth routes at vehicle speed). Vehicle frame: x forward, y left,
// z up, origin on the floor under the rear axle; world_from_vehicle poses.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/base/status.h"
#include "core/geometry/pose.h"
#include "core/geometry/trajectory.h"
#include "core/sim/world.h"

namespace camloc::sim {

// A smooth planar path, sampled densely (every ~0.1 m), with arc length.
class DensePath {
 public:
  DensePath() = default;
  // Rounds the corners of a waypoint polyline with arcs of `corner_radius_m` (clamped to
  // half the shorter leg) and samples it every `step_m`.
  static DensePath FromWaypoints(const std::vector<Eigen::Vector2d>& waypoints, double corner_radius_m,
                                 double step_m = 0.1);
  double length() const { return s_.empty() ? 0.0 : s_.back(); }
  bool empty() const { return xy_.size() < 2; }
  // Position and heading (rad, from x towards y) at arc length s (clamped to [0, length]).
  void Eval(double s, Eigen::Vector2d* xy, double* yaw) const;
  // Shifts every point sideways (left of the direction of travel) by offset(s) metres.
  DensePath Offset(const std::vector<double>& offsets) const;
  const std::vector<Eigen::Vector2d>& points() const { return xy_; }
  const std::vector<double>& arc_length() const { return s_; }

 private:
  std::vector<Eigen::Vector2d> xy_;
  std::vector<double> s_;
};

// Waypoints that drive every aisle and every cross aisle of the garage.
std::vector<Eigen::Vector2d> SurveyWaypoints(const Garage& garage);
// A random route over the aisle graph (no U-turns), at least `min_length_m` long.
std::vector<Eigen::Vector2d> RandomWaypoints(const Garage& garage, uint64_t seed, double min_length_m);

struct TrajectoryOptions {
  double min_spacing_m = 1.0, max_spacing_m = 2.0;  // between keyframes
  double speed_mps = 4.0;                            // sets the time stamps
  double lateral_amplitude_m = 0.6;                  // slow weaving within the lane
  double time_jitter_m = 0.15;                       // how much a re-drive at another time differs
  double corner_radius_m = 3.5;
  Status Check() const;
};

// world_from_vehicle keyframes of trajectory j at collection time t: the same route for
// every t (a re-drive, with a small lateral difference), `frames` keyframes.
Result<Trajectory> MakeVehicleTrajectory(const Garage& garage, int trajectory, int time, int frames,
                                         const TrajectoryOptions& options);

// world_from_vehicle on the floor at (x, y) with heading yaw and small roll/pitch (rad).
Pose VehiclePose(const Eigen::Vector2d& xy, double yaw, double roll = 0, double pitch = 0);

}  // namespace camloc::sim
