// Model configuration JSON (core/model/model_config.h); an accepted config must pass its
// own Check() and survive ModelConfigToJson -> ModelConfigFromJson.
#include "core/model/model_config.h"
#include "fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  namespace fz = camloc::fuzz;
  namespace md = camloc::model;
  const auto config = md::ModelConfigFromJson(std::string(fz::AsText(data, size)), "fuzz.json");
  fz::CheckErrorMessage(config, "fuzz.json");
  if (!config.ok()) return 0;
  const camloc::Status check = config->Check();
  if (!check.ok()) fz::Violation("accepted config fails Check(): " + check.message());
  const auto again = md::ModelConfigFromJson(md::ModelConfigToJson(*config), "saved.json");
  if (!again.ok()) fz::Violation("saved config does not load again: " + again.message());
  std::string difference;
  if (!md::SameNetwork(*config, *again, &difference)) fz::Violation("config changed on save/load: " + difference);
  return 0;
}
