// KITTI calib.txt (core/io/calibration_io.h). The first byte picks the camera (0..3) and
// whether an image size is given, the rest is the file.
#include "core/io/calibration_io.h"
#include "fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  namespace fz = camloc::fuzz;
  if (size < 1) return 0;
  const int camera = data[0] & 3;
  const bool with_size = (data[0] & 4) != 0;
  const std::string path = fz::WriteTemp("calib.txt", fz::AsText(data + 1, size - 1));
  const auto calib = camloc::io::ReadKittiCalibration(path, camera, with_size ? 1242 : 0, with_size ? 375 : 0);
  fz::CheckErrorMessage(calib, path);
  if (calib.ok()) {
    if (!calib->camera_from_lidar.IsFinite()) fz::Violation("accepted calib.txt has a non-finite camera_from_lidar");
    if (with_size) {
      const camloc::Status check = calib->camera.Check();
      if (!check.ok()) fz::Violation("accepted calib.txt has an invalid camera: " + check.message());
    }
  }
  return 0;
}
