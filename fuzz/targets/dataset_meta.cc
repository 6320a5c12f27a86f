// meta.json files of a data set (core/dataset/dataset.h, Dataset::Open): the garage's
// G0/meta.json, separator, the sequence's G0/T0_J0_K0/meta.json.
#include <filesystem>

#include "core/dataset/dataset.h"
#include "fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  namespace fz = camloc::fuzz;
  const auto [garage, sequence] = fz::SplitTwo(fz::AsText(data, size));
  const std::string gpath = fz::WriteTemp("dataset/G0/meta.json", garage);
  fz::WriteTemp("dataset/G0/T0_J0_K0/meta.json", sequence);
  const std::string root = std::filesystem::path(gpath).parent_path().parent_path().string();
  const auto dataset = camloc::dataset::Dataset::Open(root);
  fz::CheckErrorMessage(dataset);
  if (dataset.ok()) {
    for (const auto& s : dataset->sequences()) {
      if (s.frames < 1) camloc::fuzz::Violation("accepted a sequence without frames");
      fz::CheckErrorMessage(dataset->OpenSequence(s.name));  // no poses or calibration: an error
    }
  }
  return 0;
}
