// Per-frame localization errors as the EnforceNet paper reports them, and how well the
// value head's output predicts them.
//
// A frame's error is camloc::ComputePoseError(est, gt) (core/geometry/pose.h): the
// delta gt^-1 * est of world_from_camera poses, i.e. expressed in the ground-truth
// camera frame (x right, y down, z forward). E_x, E_y, E_z are the components of its
// translation (metres), E_roll, E_pitch, E_yaw the angles of its rotation about the
// camera's x, y, z axes (R = Rz(yaw) Ry(pitch) Rx(roll)), E_trans its norm and
// E_rotation its angle. Signed components are summarised by their absolute values.
#pragma once

#include <cstddef>
#include <limits>
#include <vector>

#include "core/eval/statistics.h"
#include "core/geometry/pose.h"

namespace camloc::eval {

// Per-frame errors of estimates against ground truth, pairwise.
// Precondition: est.size() == gt.size().
std::vector<PoseError> ComputeFrameErrors(const std::vector<Pose>& est, const std::vector<Pose>& gt);

// Statistics (mean, median, RMSE, p95, max, ...) of each error column over the frames.
struct FrameErrorSummary {
  size_t num_frames = 0;
  Statistics trans_m;        // E_trans, metres
  Statistics rot_deg;        // E_rotation, degrees
  Statistics rot_rad;        // E_rotation, radians
  Statistics abs_x_m;        // |E_x|, metres (camera x, right)
  Statistics abs_y_m;        // |E_y|, metres (camera y, down)
  Statistics abs_z_m;        // |E_z|, metres (camera z, forward)
  Statistics abs_roll_deg;   // |E_roll|, degrees (about camera x)
  Statistics abs_pitch_deg;  // |E_pitch|, degrees (about camera y)
  Statistics abs_yaw_deg;    // |E_yaw|, degrees (about camera z)
};
FrameErrorSummary SummarizeFrameErrors(const std::vector<PoseError>& errors);

// One column of the per-frame errors, in the unit the name says.
enum class ErrorColumn { kTransM, kRotDeg, kRotRad, kAbsXM, kAbsYM, kAbsZM, kAbsRollDeg, kAbsPitchDeg, kAbsYawDeg };
std::vector<double> ErrorColumnValues(const std::vector<PoseError>& errors, ErrorColumn column);
const Statistics& SummaryColumn(const FrameErrorSummary& summary, ErrorColumn column);

// How well the value head (a per-frame score produced without ground truth) tells a
// failed frame from a good one.
struct ValueHeadOptions {
  double failure_trans_m = 0.20;  // a frame with E_trans above this (metres) is a failure
  // A frame is flagged when its value is beyond this; NaN (the default): no threshold, so
  // nothing is flagged and the rates that depend on it are NaN (Spearman and the ROC area
  // need none).
  double value_threshold = std::numeric_limits<double>::quiet_NaN();
  // False (the default) when the value is a confidence, larger for a better frame (flag
  // value < threshold): the scores camloc's localizers write (Localizer's value: EnforceNet's
  // V, about -L_pose; the NMI score). True when it grows with the expected error (flag
  // value > threshold).
  bool higher_value_means_worse = false;
};

struct ValueHeadReport {
  size_t num_frames = 0;
  size_t num_failures = 0;          // frames with E_trans > failure_trans_m
  size_t num_flagged = 0;           // frames the value flags
  size_t num_detected = 0;          // failures that are flagged (true positives)
  size_t num_false_alarms = 0;      // good frames that are flagged (false positives)
  double spearman = 0;              // rank correlation of value and E_trans; NaN if undefined
  double detection_rate = 0;        // num_detected / num_failures; NaN without failures or threshold
  double false_alarm_rate = 0;      // num_false_alarms / good frames; NaN without good frames or threshold
  double precision = 0;             // num_detected / num_flagged; NaN when nothing is flagged
  // Threshold-free separability: the probability that a random failure has a worse value
  // than a random good frame (ties count one half), the ROC area. NaN when either class
  // is empty. 0.5 is chance.
  double auc = 0;
};

// `values[i]` is the value head's output for frame i, `trans_errors_m[i]` its E_trans.
// Precondition: equal sizes.
ValueHeadReport AnalyzeValueHead(const std::vector<double>& values,
                                 const std::vector<double>& trans_errors_m,
                                 const ValueHeadOptions& options = {});

}  // namespace camloc::eval
