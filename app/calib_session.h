// The state of the calibration debugger, without Qt: one rig (camera image, LiDAR scan in
// the LiDAR frame, calibration), the camera_from_lidar extrinsic as the user edits it
// (calib::ExtrinsicEditor: nudges, sliders, undo / redo / reset, blink), the alignment
// scores of every extrinsic the user moved through, and the overlay image of the scan
// projected with the extrinsic on show.
//
// Frames and units as in core/calib: camera_from_lidar maps LiDAR points (metres) into the
// OpenCV camera frame; corrections are x, y, z in metres and roll, pitch, yaw in degrees
// about the camera's axes (extrinsic_editor.h).
//
// Threads: a CalibSession is used from one thread (the GUI thread). The rig data and the
// scorer are immutable and shared, so long jobs (refinement, sweeps) take them by
// shared_ptr and run elsewhere while the user goes on editing.
#pragma once

#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/base/status.h"
#include "core/calib/alignment_score.h"
#include "core/calib/calib_formats.h"
#include "core/calib/extrinsic_editor.h"
#include "core/calib/refine.h"
#include "core/geometry/point_cloud.h"

namespace camloc::app {

// What a rig is read from. `extrinsic` is only for OpenCalib, whose intrinsic and extrinsic
// are two files (when empty, the extrinsic is looked up beside the intrinsic file).
struct CalibRigPaths {
  std::string image, scan, calib, extrinsic;
  int kitti_camera = 2;  // P0..P3 of a KITTI calib.txt
};

// One rig as read from disk, unchecked (CalibSession::Open checks it).
struct CalibRigData {
  CalibRigPaths paths;
  cv::Mat image;         // CV_8UC3 BGR
  PointCloud scan;       // LiDAR frame, metres; intensity optional
  calib::RigCalibration rig;
};

// Reads the three inputs. Errors name the file and what is wrong with it.
Result<CalibRigData> LoadCalibRig(const CalibRigPaths& paths);

enum class PointColor { kDepth = 0, kIntensity = 1 };

struct CalibOverlayOptions {
  PointColor color = PointColor::kDepth;
  bool occlusion_filter = false;  // hide far points seen through gaps of near ones
  int point_radius_px = 1;        // 0 = one pixel per point
  double min_depth_m = 2.0;       // colour scale of kDepth (near red, far blue)
  double max_depth_m = 50.0;
  double alpha = 0.9;             // weight of the point colour over the image
  bool depth_scale = false;       // append a colour bar with metre labels (kDepth)
};

// Alignment of the scan with the image at one extrinsic (alignment_score.h): NMI in
// [1, 2] (0 when too few pixels are hit or the scan has no intensity), edge score in
// multiples of a random placement (1 = no better than chance).
using CalibScores = calib::ScoreDetails;

// One entry of the score history: the scores after an edit.
struct ScoreSample {
  int index = 0;          // 0, 1, 2, ... in the order the user made the edits
  std::string label;      // "open", "nudge x +0.01 m", "undo", "auto-refine", ...
  CalibScores scores;
};

// How a 1-D cost landscape looks around its best offset:
//   kSharp     a clear single peak;
//   kFlat      the score hardly changes over the range (this axis is not constrained by
//              this image and scan);
//   kAmbiguous another local maximum, well away from the best, scores nearly as high.
enum class SweepShape { kSharp, kFlat, kAmbiguous };
const char* ToString(SweepShape shape);  // "sharp", "flat", "ambiguous"
struct SweepVerdict {
  SweepShape shape = SweepShape::kSharp;
  double best_offset = 0;   // metres or degrees
  double relative_range = 0;  // (max - min) / (max - baseline) of the scores
  double runner_up_ratio = 0; // the best other local maximum / the best (0 when none)
  std::string text;         // one line for the log
};
// Scores are compared with what chance gives (`baseline`: ScoreBaseline of the method):
// `relative_range` is (max - min) / (max - baseline). Under `flat_below` the landscape is
// flat; a second local maximum at least `ambiguous_above` of the way from the minimum to
// the best, and more than a fifth of the range away from it, makes it ambiguous.
SweepVerdict ClassifySweep(const calib::Sweep1D& sweep, double baseline = 0.0, double flat_below = 0.05,
                           double ambiguous_above = 0.9);
// What a random placement scores: NMI 1 (independent), edge 1 (chance), combined 0.1.
double ScoreBaseline(calib::ScoreMethod method);

class CalibSession {
 public:
  CalibSession();
  ~CalibSession();
  CalibSession(CalibSession&&) = default;
  CalibSession& operator=(CalibSession&&) = default;

  // Checks the image against the calibration (calib::ApplyImageSize: a size mismatch is
  // an error that names both), prepares the scorer, and starts a fresh edit history at the
  // calibration's extrinsic. On error the session keeps what it had.
  Status Open(CalibRigData data);
  bool is_open() const { return static_cast<bool>(data_); }

  const CalibRigData& data() const { return *data_; }
  std::shared_ptr<const CalibRigData> shared_data() const { return data_; }
  const PinholeCamera& camera() const { return data_->rig.camera(); }
  // The scorer of the live readout (full resolution, combined: NMI and edge both).
  std::shared_ptr<const calib::AlignmentScorer> scorer() const { return scorer_; }

  // --- Editing (each one undo step; each appends a ScoreSample). ---
  calib::ExtrinsicEditor& editor() { return editor_; }
  const calib::ExtrinsicEditor& editor() const { return editor_; }
  void SetCoarse(bool coarse) { coarse_ = coarse; }
  bool coarse() const { return coarse_; }
  void Nudge(calib::Axis axis, int steps) { Nudge(axis, steps, coarse_); }  // the current step size
  void Nudge(calib::Axis axis, int steps, bool coarse);
  // A slider or spin box value: the correction along `axis`. `merge` joins a drag into one
  // undo step.
  void SetAxis(calib::Axis axis, double value, bool merge = false);
  void SetEdited(const Pose& camera_from_lidar, const std::string& label);
  bool Undo();
  bool Redo();
  void Reset();
  // Blink: show (and score) the original calibration instead of the edit.
  void SetBlink(bool showing_original) { editor_.SetShowingOriginal(showing_original); }
  bool blinking() const { return editor_.showing_original(); }

  const Pose& original() const { return editor_.original(); }
  const Pose& edited() const { return editor_.edited(); }
  const Pose& shown() const { return editor_.shown(); }
  calib::Correction correction() const { return editor_.correction(); }

  // --- Scores. ---
  CalibScores Score(const Pose& camera_from_lidar) const;
  // Of the extrinsic on show (kept from the last edit, not scored again).
  const CalibScores& ShownScores() const { return blinking() ? original_scores_ : history_.back().scores; }
  const CalibScores& original_scores() const { return original_scores_; }
  // Every edit's scores, oldest first (at most kMaxHistory, the oldest dropped first).
  const std::vector<ScoreSample>& score_history() const { return history_; }
  static constexpr size_t kMaxHistory = 2000;

  // --- Overlay. ---
  CalibOverlayOptions& overlay_options() { return overlay_options_; }
  const CalibOverlayOptions& overlay_options() const { return overlay_options_; }
  // The image with the scan projected by the extrinsic on show: CV_8UC3 of the image's
  // size (wider by the colour bar when depth_scale).
  cv::Mat RenderOverlay() const;
  cv::Mat RenderOverlay(const Pose& camera_from_lidar) const;
  int64_t last_points_drawn() const { return last_points_drawn_; }

  // --- Save. ---
  // The rig with the edited extrinsic, written as `format` (calib::WriteRigCalibration).
  Status Save(const std::string& path, calib::CalibFormat format, std::vector<std::string>* written = nullptr) const;
  calib::CalibFormat input_format() const { return data_->rig.format; }

  // --- Long jobs (run anywhere: they only read shared, immutable data). ---
  struct RefineRequest {
    std::shared_ptr<const CalibRigData> data;
    Pose start;
    calib::ScoreOptions score;
    calib::RefineOptions refine;
  };
  // A refinement from the extrinsic being edited, with `method`.
  RefineRequest MakeRefineRequest(calib::ScoreMethod method) const;
  static Result<calib::RefineResult> RunRefine(const RefineRequest& request, Progress* progress);
  // Takes a refinement's result as one undoable edit ("auto-refine").
  void ApplyRefinement(const calib::RefineResult& result);

  struct SweepRequest {
    std::shared_ptr<const calib::AlignmentScorer> scorer;
    Pose center;
    calib::Axis axis_a = calib::Axis::kYaw;
    double half_range_a = 2.0;
    bool two_axes = false;
    calib::Axis axis_b = calib::Axis::kPitch;
    double half_range_b = 2.0;
    int steps = 41;
  };
  struct SweepResult {
    bool two_axes = false;
    calib::Sweep1D sweep;    // one axis
    calib::Sweep2D sweep2d;  // two axes
  };
  // Around the edited extrinsic, with a scorer of `method` (the live scorer for kCombined).
  Result<SweepRequest> MakeSweepRequest(calib::ScoreMethod method) const;
  static Result<SweepResult> RunSweep(const SweepRequest& request, Progress* progress);

 private:
  void Record(const std::string& label);

  std::shared_ptr<const CalibRigData> data_;
  std::shared_ptr<const calib::AlignmentScorer> scorer_;
  calib::ExtrinsicEditor editor_;
  bool coarse_ = false;
  CalibScores original_scores_;
  std::vector<ScoreSample> history_;
  int next_sample_ = 0;
  CalibOverlayOptions overlay_options_;
  mutable int64_t last_points_drawn_ = 0;
};

// The step sizes the debugger uses: fine 1 cm / 0.1 deg, coarse 10 cm / 1 deg.
calib::NudgeSteps DebuggerSteps();

}  // namespace camloc::app
