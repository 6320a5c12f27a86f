// Trajectory files: TUM, KITTI odometry poses, EuRoC ground-truth CSV.
//
//  * TUM:   one pose a line, "t tx ty tz qx qy qz qw" (seconds, metres, Hamilton unit
//           quaternion); '#' starts a comment; blank lines are skipped.
//  * KITTI: one pose a line, 12 values, the 3x4 matrix [R|t] row-major; no timestamps
//           unless a separate times file (one time in seconds a line) is given.
//  * EuRoC: CSV "#timestamp [ns], p_RS_R_x [m], p_RS_R_y, p_RS_R_z, q_RS_w [], q_RS_x,
//           q_RS_y, q_RS_z, ..." (further columns ignored); timestamps in nanoseconds.
// Errors name the file, the line and what was expected there.
#pragma once

#include <string>

#include "core/base/status.h"
#include "core/geometry/trajectory.h"

namespace camloc::io {

enum class TrajectoryFormat { kAuto, kTum, kKitti, kEuroc };

std::string ToString(TrajectoryFormat f);                        // "auto", "tum", ...
Result<TrajectoryFormat> ParseTrajectoryFormat(const std::string& name);

// Looks at the extension and the first data lines.
Result<TrajectoryFormat> DetectTrajectoryFormat(const std::string& path);

// `kitti_times_path` (optional) gives KITTI poses their timestamps.
Result<Trajectory> ReadTrajectory(const std::string& path,
                                  TrajectoryFormat format = TrajectoryFormat::kAuto,
                                  const std::string& kitti_times_path = "");
// Writes with full precision (17 significant digits); kAuto picks by extension
// (.tum/.txt -> TUM, .kitti -> KITTI, .csv -> EuRoC). Atomic (temporary file + rename).
Status WriteTrajectory(const std::string& path, const Trajectory& trajectory,
                       TrajectoryFormat format = TrajectoryFormat::kTum);

}  // namespace camloc::io
