#include "core/localize/localizer.h"

#include <sstream>

#include "core/base/enum_names.h"

namespace camloc::localize {

Status CheckFrame(const Frame& frame) {
  const Status cam = frame.camera.Check();
  if (!cam.ok()) return Status::Error("frame " + std::to_string(frame.index) + ": bad camera: " + cam.message());
  if (frame.image.empty()) return Status::Error("frame " + std::to_string(frame.index) + ": the image is empty");
  if (frame.image.depth() != CV_8U || (frame.image.channels() != 1 && frame.image.channels() != 3)) {
    std::ostringstream s;
    s << "frame " << frame.index << ": the image has " << frame.image.channels()
      << " channel(s) of depth code " << frame.image.depth()
      << "; expected 8-bit BGR (CV_8UC3) or grey (CV_8UC1)";
    return Status::Error(s.str());
  }
  if (frame.image.cols != frame.camera.width || frame.image.rows != frame.camera.height) {
    std::ostringstream s;
    s << "frame " << frame.index << ": the image is " << frame.image.cols << "x" << frame.image.rows
      << " pixels but the calibration is for " << frame.camera.width << "x" << frame.camera.height;
    return Status::Error(s.str());
  }
  return Status::Ok();
}

constexpr EnumName<StopReason> kStopReasonNames[] = {{StopReason::kConverged, "converged"},
                                                     {StopReason::kMaxIterations, "max_iterations"},
                                                     {StopReason::kCancelled, "cancelled"}};

std::string ToString(StopReason reason) { return NameOf(kStopReasonNames, reason); }

Result<StopReason> ParseStopReason(const std::string& name) {
  return ParseName(kStopReasonNames, name, "stop reason");
}

void PoseStep(const Pose& a, const Pose& b, double* trans_m, double* rot_deg) {
  const Pose d = a.Inverse() * b;
  *trans_m = d.translation().norm();
  *rot_deg = RadToDeg(RotationAngle(d.rotation()));
}

}  // namespace camloc::localize
