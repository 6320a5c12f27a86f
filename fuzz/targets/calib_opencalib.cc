// OpenCalib JSON calibration pair (core/calib/calib_formats.h): intrinsic file, separator,
// extrinsic file. Also read through ReadRigCalibration (format recognition, pair lookup).
#include "core/calib/calib_formats.h"
#include "fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  namespace fz = camloc::fuzz;
  const auto [intrinsic, extrinsic] = fz::SplitTwo(fz::AsText(data, size));
  const std::string ipath = fz::WriteTemp("opencalib/center_camera-intrinsic.json", intrinsic);
  const std::string epath =
      fz::WriteTemp("opencalib/top_center_lidar-to-center_camera-extrinsic.json", extrinsic);
  const auto rig = camloc::calib::ReadOpenCalib(ipath, epath);
  fz::CheckErrorMessage(rig);
  if (rig.ok() && !rig->calib.camera_from_lidar.IsFinite())
    fz::Violation("accepted OpenCalib pair has a non-finite camera_from_lidar");
  const auto rig2 = camloc::calib::ReadRigCalibration(ipath);
  fz::CheckErrorMessage(rig2);
  return 0;
}
