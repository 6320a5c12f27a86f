// PLY files (ascii, binary; header names mapped by camloc) (core/io/point_cloud_io.h).
#include "fuzz/targets/point_cloud_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  namespace fz = camloc::fuzz;
  fz::ReadAndCheck(fz::WriteTemp("cloud.ply", fz::AsText(data, size)));
  return 0;
}
