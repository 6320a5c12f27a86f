// splits.json of a data set (core/dataset/splits.h).
#include "core/dataset/splits.h"
#include "fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  namespace fz = camloc::fuzz;
  namespace ds = camloc::dataset;
  const std::string path = fz::WriteTemp("splits.json", fz::AsText(data, size));
  const auto splits = ds::ReadSplitsJson(path);
  fz::CheckErrorMessage(splits, path);
  if (splits.ok()) {
    for (ds::Setting s : ds::AllSettings())
      for (ds::TrainingMode m : {ds::TrainingMode::kPure, ds::TrainingMode::kMix})
        for (ds::Part p : {ds::Part::kTrain, ds::Part::kVal, ds::Part::kTest})
          fz::CheckErrorMessage(splits->Frames(s, m, p));
  }
  return 0;
}
