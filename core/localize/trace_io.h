// The localization trace as JSON, for `camloc-cli localize --trace` and the GUI.
//
// {"format": "camloc-localize-trace", "version": 1, "frames": [
//   {"frame": 12, "stamp": 1.2, "method": "enforcenet", "stop_reason": "converged",
//    "initial": POSE, "estimate": POSE, "value": -0.03 | null, "evaluations": 13,
//    "total_ms": 21.5,
//    "iterations": [
//      {"pose_before": POSE, "pose_after": POSE, "chosen": 2, "value": -0.05,
//       "step_trans_m": 0.31, "step_rot_deg": 2.2, "spread_trans_m": 0.25,
//       "spread_rot_deg": 2.5, "render_ms": 3.1, "predict_ms": 6.0, "total_ms": 9.4,
//       "candidates": [{"pose": POSE, "value": -0.2, "delta": POSE, "corrected": POSE}, ...]}]}]}
// POSE = {"t": [x, y, z], "q": [qx, qy, qz, qw]}: world_from_camera (delta: dP, the depth
// camera's frame), metres, Hamilton quaternion. NaN values are written as null.
// Without candidates (with_candidates = false) every "candidates" array is empty.
#pragma once

#include <string>
#include <vector>

#include "core/base/status.h"
#include "core/localize/localizer.h"

namespace camloc::localize {

struct FrameTrace {
  int64_t frame = 0;
  double stamp_s = 0;
  LocalizationResult result;
};

std::string TraceToJson(const std::vector<FrameTrace>& frames, bool with_candidates = true);
// Writes TraceToJson atomically (temporary file + rename).
Status WriteTraceJson(const std::string& path, const std::vector<FrameTrace>& frames,
                      bool with_candidates = true);
// Reads WriteTraceJson's output; errors name the file and the JSON path of the bad field.
Result<std::vector<FrameTrace>> ReadTraceJson(const std::string& path);

}  // namespace camloc::localize
