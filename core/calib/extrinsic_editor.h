// The camera_from_lidar extrinsic as a user edits it: nudges (fine / coarse steps) along
// six axes, direct values for sliders, undo/redo, reset, and a blink state that shows the
// original instead of the edited extrinsic. A GUI panel is a thin view over this object.
//
// Axes. An edit is a correction (t, R) of the original, in the camera's axes:
//   camera_from_lidar_edited = (R * R_original, t_original + t),
//   R = Rz(yaw) Ry(pitch) Rx(roll),
// with t = (x, y, z) in metres along the camera's right, down and forward axes, and roll,
// pitch, yaw the angles about those axes, turning the scan about the LiDAR's origin. So "+x"
// moves the projected points right, "+pitch" (about camera y) swings them right too, and
// translation and rotation stay independent: a rotation nudge leaves x, y, z as they were.
// Rotation nudges compose on the left, so each one acts about the camera axes whatever was
// done before. This keeps clear of the gimbal lock that the absolute angles of a typical
// LiDAR-to-camera rotation sit on (the LiDAR's forward axis is the camera's z: pitch = -90 deg).
#pragma once

#include <string>
#include <vector>

#include "core/geometry/pose.h"

namespace camloc::calib {

enum class Axis { kX = 0, kY, kZ, kRoll, kPitch, kYaw };
const char* ToString(Axis axis);  // "x", "y", "z", "roll", "pitch", "yaw"
bool ParseAxis(const std::string& name, Axis* axis);
inline bool IsRotation(Axis a) { return a >= Axis::kRoll; }

// A camera-frame correction (x, y, z in metres; roll, pitch, yaw in degrees).
struct Correction {
  Vector6d values = Vector6d::Zero();  // x y z (m) roll pitch yaw (deg)
  double& operator[](Axis a) { return values(static_cast<int>(a)); }
  double operator[](Axis a) const { return values(static_cast<int>(a)); }
};

// The corrected extrinsic (see above).
Pose ApplyCorrection(const Pose& base_camera_from_lidar, const Correction& c);
// The correction that takes `from` to `to`: to = ApplyCorrection(from, c).
Correction CorrectionBetween(const Pose& from_camera_from_lidar, const Pose& to_camera_from_lidar);

// Error of an estimated extrinsic against a reference, the size of the correction between
// them: |t_est - t_ref| (metres; how far the LiDAR origin lies from where the reference puts
// it, in the camera frame) and the angle of R_est R_ref^T (degrees).
struct ExtrinsicError {
  double trans_m = 0;
  double rot_deg = 0;
};
ExtrinsicError CompareExtrinsics(const Pose& est_camera_from_lidar, const Pose& ref_camera_from_lidar);

struct NudgeSteps {
  double fine_trans_m = 0.005;
  double coarse_trans_m = 0.05;
  double fine_rot_deg = 0.1;
  double coarse_rot_deg = 1.0;
};

class ExtrinsicEditor {
 public:
  explicit ExtrinsicEditor(const Pose& original_camera_from_lidar = Pose(), NudgeSteps steps = {});

  const Pose& original() const { return original_; }
  const Pose& edited() const { return edited_; }
  // What to draw: the original while blinking, else the edited extrinsic.
  const Pose& shown() const { return showing_original_ ? original_ : edited_; }
  // The edit as a correction of the original (what sliders show).
  Correction correction() const { return CorrectionBetween(original_, edited_); }
  // The edited extrinsic's own translation (m) and roll, pitch, yaw (deg), for display.
  Vector6d AbsoluteValues() const;
  bool modified() const;

  NudgeSteps& steps() { return steps_; }
  const NudgeSteps& steps() const { return steps_; }

  // One undo step each.
  void Nudge(Axis axis, int steps, bool coarse = false);  // steps may be negative
  // Sets one slider (the correction along `axis`, metres or degrees), keeping the others.
  // With `merge`, consecutive SetAxis calls on the same axis (a slider drag) make one step.
  void SetAxis(Axis axis, double value, bool merge = false);
  void SetCorrection(const Correction& c);
  void SetEdited(const Pose& camera_from_lidar, const std::string& label = "set extrinsic");
  void Reset();  // back to the original (undoable)
  // Makes the edited extrinsic the new original (after saving); clears the history.
  void CommitAsOriginal();

  bool CanUndo() const { return !undo_.empty(); }
  bool CanRedo() const { return !redo_.empty(); }
  std::string UndoLabel() const { return undo_.empty() ? "" : undo_.back().label; }
  std::string RedoLabel() const { return redo_.empty() ? "" : redo_.back().label; }
  bool Undo();
  bool Redo();

  // Blink: show the original instead of the edited extrinsic (no undo step).
  void SetShowingOriginal(bool on) { showing_original_ = on; }
  void ToggleBlink() { showing_original_ = !showing_original_; }
  bool showing_original() const { return showing_original_; }

 private:
  struct Step {
    std::string label;
    Pose before, after;
    int merge_axis = -1;  // axis of a mergeable slider step
  };
  void Push(const Pose& after, std::string label, int merge_axis = -1);

  Pose original_, edited_;
  NudgeSteps steps_;
  std::vector<Step> undo_, redo_;
  bool showing_original_ = false;
};

}  // namespace camloc::calib
