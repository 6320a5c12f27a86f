// PCD files (ascii, binary, binary_compressed) as camloc reads them (core/io/point_cloud_io.h).
#include "fuzz/targets/point_cloud_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  namespace fz = camloc::fuzz;
  fz::ReadAndCheck(fz::WriteTemp("cloud.pcd", fz::AsText(data, size)));
  return 0;
}
