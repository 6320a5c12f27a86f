// Trajectory files (core/io/trajectory_io.h), one target per format: CAMLOC_FUZZ_FORMAT is
// kTum, kKitti or kEuroc. KITTI inputs may carry a times file after the separator.
#include "core/io/trajectory_io.h"
#include "fuzz/fuzz_common.h"

#ifndef CAMLOC_FUZZ_FORMAT
#error "define CAMLOC_FUZZ_FORMAT"
#endif

using camloc::io::TrajectoryFormat;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  namespace fz = camloc::fuzz;
  constexpr TrajectoryFormat kFormat = TrajectoryFormat::CAMLOC_FUZZ_FORMAT;
  std::string path, times;
  if (kFormat == TrajectoryFormat::kKitti) {
    const auto [poses, stamps] = fz::SplitTwo(fz::AsText(data, size));
    path = fz::WriteTemp("poses.kitti", poses);
    if (!stamps.empty()) times = fz::WriteTemp("times.txt", stamps);
  } else {
    path = fz::WriteTemp(kFormat == TrajectoryFormat::kTum ? "poses.tum" : "poses.csv",
                         fz::AsText(data, size));
  }
  const auto traj = camloc::io::ReadTrajectory(path, kFormat, times);
  // The message names the file at fault: the poses or the times file.
  fz::CheckErrorMessage(traj);
  if (!traj.ok() && traj.message().find(path) == std::string::npos &&
      (times.empty() || traj.message().find(times) == std::string::npos))
    fz::Violation("error message names neither input file: " + traj.message());
  if (traj.ok()) {
    const camloc::Status check = traj->Check();
    if (!check.ok()) fz::Violation("accepted trajectory fails Trajectory::Check: " + check.message());
  }
  // Detection reads the same file and must not crash either.
  const auto detected = camloc::io::DetectTrajectoryFormat(path);
  fz::CheckErrorMessage(detected);
  return 0;
}
