// The common interface of camloc's localizers: a camera frame, an initial guess of its pose
// in the map, and an estimate with a per-iteration trace that a viewer can step through.
//
// Poses are world_from_camera (p_world = pose * p_camera), camera frame as in
// core/geometry/camera.h (x right, y down, z forward, metres). Every localizer reports a
// score where higher is better: the learned localizer the value head's V (about -L_pose,
// closer to 0 is better), the NMI baseline the normalised mutual information in [1, 2].
#pragma once

#include <cstdint>
#include <limits>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/base/progress.h"
#include "core/base/status.h"
#include "core/geometry/camera.h"
#include "core/geometry/pose.h"

namespace camloc::localize {

// One camera image to localize.
struct Frame {
  cv::Mat image;          // CV_8UC3 (BGR) or CV_8UC1 (grey), camera.height x camera.width
  PinholeCamera camera;   // intrinsics of `image`
  int64_t index = 0;      // position in its sequence; mixed into the candidate seed
  double stamp_s = 0;     // seconds (informational)
};

// Checks what every localizer needs of a frame: a valid camera, an 8-bit 1- or 3-channel
// image of the camera's size. The message says what was found and what was expected.
Status CheckFrame(const Frame& frame);

constexpr double kNoValue = std::numeric_limits<double>::quiet_NaN();

// A pose examined during one iteration.
struct CandidateTrace {
  Pose world_from_camera;           // where the map was rendered
  double value = kNoValue;          // score of this pose (higher is better); NaN if none
  Pose delta;                       // predicted dP = P_d^-1 * P_i (identity for NMI)
  Pose corrected;                   // world_from_camera * delta
};

struct IterationTrace {
  Pose pose_before;                       // estimate at the start of the iteration
  std::vector<CandidateTrace> candidates; // learned: [0] is pose_before; NMI: the simplex
  int chosen = 0;                         // index into candidates
  Pose pose_after;                        // estimate at the end of the iteration
  double value = kNoValue;                // score of the chosen candidate
  double step_trans_m = 0;                // |translation| of pose_before^-1 * pose_after
  double step_rot_deg = 0;                // its rotation angle
  double spread_trans_m = 0;              // candidate spread (learned) or simplex step (NMI)
  double spread_rot_deg = 0;
  double render_ms = 0;                   // time spent rendering the map
  double predict_ms = 0;                  // network (learned) or score (NMI) time
  double total_ms = 0;
  int stage = 0;  // which stage of a ChainedLocalizer made it (0 otherwise)
};

enum class StopReason { kConverged, kMaxIterations, kCancelled };
std::string ToString(StopReason reason);  // "converged", "max_iterations", "cancelled"
Result<StopReason> ParseStopReason(const std::string& name);

struct LocalizationResult {
  std::string method;                     // "enforcenet", "poseregression", "nmi", ...
  Pose initial;                           // the initial guess given
  Pose world_from_camera;                 // the estimate; == iterations.back().pose_after
  double value = kNoValue;                // score of the estimate (higher is better)
  std::vector<IterationTrace> iterations;
  StopReason stop_reason = StopReason::kMaxIterations;
  int evaluations = 0;                    // poses rendered and scored in all
  double total_ms = 0;
  // MultiStartLocalizer: the starts whose end lies within its radius of the estimate (the
  // estimate's own included), and the median distance (m) of the other ends from it.
  // 0 and NaN from the other localizers.
  int agreeing_starts = 0;
  double start_spread_m = kNoValue;
  bool has_value() const { return value == value; }
};

class Localizer {
 public:
  virtual ~Localizer() = default;
  // Fails (with the reason) on a bad frame, a non-finite initial pose, an empty map or a
  // failed render. `progress` (optional) gets one report per iteration and may cancel:
  // the result then holds the iterations done, stop_reason kCancelled.
  virtual Result<LocalizationResult> Localize(const Frame& frame, const Pose& initial,
                                              Progress* progress = nullptr) const = 0;
  virtual std::string name() const = 0;
};

// Step between two poses: translation (m) and rotation (deg) of a^-1 * b.
void PoseStep(const Pose& a, const Pose& b, double* trans_m, double* rot_deg);

}  // namespace camloc::localize
