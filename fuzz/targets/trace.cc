// Localization trace JSON (core/localize/trace_io.h); an accepted trace must survive a
// write and a read.
#include "core/localize/trace_io.h"
#include "fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  namespace fz = camloc::fuzz;
  namespace lc = camloc::localize;
  const std::string path = fz::WriteTemp("trace.json", fz::AsText(data, size));
  const auto trace = lc::ReadTraceJson(path);
  fz::CheckErrorMessage(trace, path);
  if (trace.ok()) {
    const std::string again_path = fz::WriteTemp("again.json", lc::TraceToJson(*trace));
    const auto again = lc::ReadTraceJson(again_path);
    if (!again.ok()) fz::Violation("a written trace does not read again: " + again.message());
    if (again->size() != trace->size()) fz::Violation("frame count changed on write/read");
  }
  return 0;
}
