// camloc calib.yaml (core/io/calibration_io.h over core/io/yaml_reader.h).
#include "core/io/calibration_io.h"
#include "fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  namespace fz = camloc::fuzz;
  const std::string path = fz::WriteTemp("calib.yaml", fz::AsText(data, size));
  const auto calib = camloc::io::ReadCalibrationYaml(path);
  fz::CheckErrorMessage(calib, path);
  if (calib.ok()) {
    const camloc::Status check = calib->camera.Check();
    if (!check.ok()) fz::Violation("accepted calib.yaml has an invalid camera: " + check.message());
    if (!calib->camera_from_lidar.IsFinite()) fz::Violation("accepted calib.yaml has a non-finite camera_from_lidar");
  }
  return 0;
}
