#include "core/calib/extrinsic_editor.h"

#include <cstdio>

namespace camloc::calib {

const char* ToString(Axis axis) {
  static const char* kNames[] = {"x", "y", "z", "roll", "pitch", "yaw"};
  return kNames[static_cast<int>(axis)];
}

bool ParseAxis(const std::string& name, Axis* axis) {
  for (int i = 0; i < 6; ++i)
    if (name == ToString(static_cast<Axis>(i))) {
      *axis = static_cast<Axis>(i);
      return true;
    }
  return false;
}

Pose ApplyCorrection(const Pose& base, const Correction& c) {
  const Vector6d& v = c.values;
  const Eigen::Quaterniond R = QuaternionFromRollPitchYaw(DegToRad(v(3)), DegToRad(v(4)), DegToRad(v(5)));
  return Pose(R * base.rotation(), base.translation() + v.head<3>());
}

Correction CorrectionBetween(const Pose& from, const Pose& to) {
  Correction c;
  c.values.head<3>() = to.translation() - from.translation();
  c.values.tail<3>() = RollPitchYawFromQuaternion(to.rotation() * from.rotation().inverse()) * RadToDeg(1.0);
  return c;
}

ExtrinsicError CompareExtrinsics(const Pose& est, const Pose& ref) {
  return {(est.translation() - ref.translation()).norm(),
          RadToDeg(RotationAngle(est.rotation() * ref.rotation().inverse()))};
}

ExtrinsicEditor::ExtrinsicEditor(const Pose& original, NudgeSteps steps)
    : original_(original), edited_(original), steps_(steps) {}

Vector6d ExtrinsicEditor::AbsoluteValues() const {
  Vector6d v;
  v.head<3>() = edited_.translation();
  v.tail<3>() = RollPitchYawFromQuaternion(edited_.rotation()) * RadToDeg(1.0);
  return v;
}

bool ExtrinsicEditor::modified() const {
  const ExtrinsicError e = CompareExtrinsics(edited_, original_);
  return e.trans_m > 1e-12 || e.rot_deg > 1e-10;
}

void ExtrinsicEditor::Push(const Pose& after, std::string label, int merge_axis) {
  if (merge_axis >= 0 && !undo_.empty() && undo_.back().merge_axis == merge_axis && redo_.empty()) {
    undo_.back().after = after;
  } else {
    undo_.push_back({std::move(label), edited_, after, merge_axis});
  }
  redo_.clear();
  edited_ = after;
}

void ExtrinsicEditor::Nudge(Axis axis, int n, bool coarse) {
  if (n == 0) return;
  Correction d;
  const double step = IsRotation(axis) ? (coarse ? steps_.coarse_rot_deg : steps_.fine_rot_deg)
                                       : (coarse ? steps_.coarse_trans_m : steps_.fine_trans_m);
  d[axis] = n * step;
  char label[64];
  std::snprintf(label, sizeof label, "nudge %s %+g %s", ToString(axis), d[axis], IsRotation(axis) ? "deg" : "m");
  Push(ApplyCorrection(edited_, d), label);
}

void ExtrinsicEditor::SetAxis(Axis axis, double value, bool merge) {
  Correction c = correction();
  c[axis] = value;
  Push(ApplyCorrection(original_, c), std::string("set ") + ToString(axis), merge ? static_cast<int>(axis) : -1);
}

void ExtrinsicEditor::SetCorrection(const Correction& c) { Push(ApplyCorrection(original_, c), "set correction"); }

void ExtrinsicEditor::SetEdited(const Pose& p, const std::string& label) { Push(p, label); }

void ExtrinsicEditor::Reset() {
  if (!modified()) return;
  Push(original_, "reset");
}

void ExtrinsicEditor::CommitAsOriginal() {
  original_ = edited_;
  undo_.clear();
  redo_.clear();
}

bool ExtrinsicEditor::Undo() {
  if (undo_.empty()) return false;
  edited_ = undo_.back().before;
  redo_.push_back(undo_.back());
  redo_.back().merge_axis = -1;
  undo_.pop_back();
  return true;
}

bool ExtrinsicEditor::Redo() {
  if (redo_.empty()) return false;
  edited_ = redo_.back().after;
  undo_.push_back(redo_.back());
  redo_.pop_back();
  return true;
}

}  // namespace camloc::calib
