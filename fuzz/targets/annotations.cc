// annotations.json (core/annotate/annotation_json.h), from memory and from a file; an
// accepted set must survive a save and reload unchanged.
#include "core/annotate/annotation_json.h"
#include "fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  namespace fz = camloc::fuzz;
  namespace an = camloc::annotate;
  const std::string text(fz::AsText(data, size));
  an::LoadErrorKind kind = an::LoadErrorKind::kNone;
  const auto set = an::AnnotationsFromJson(text, "fuzz.json", &kind);
  fz::CheckErrorMessage(set);
  if (!set.ok() && kind == an::LoadErrorKind::kNone) fz::Violation("error without a LoadErrorKind");
  if (set.ok()) {
    const std::string saved = an::AnnotationsToJson(*set);
    const auto again = an::AnnotationsFromJson(saved, "saved.json");
    if (!again.ok()) fz::Violation("saved annotations do not load again: " + again.message());
    if (an::AnnotationsToJson(*again) != saved) fz::Violation("save/load/save is not stable");
    (void)an::AnnotationsToCsv(*set);
  }
  const std::string path = fz::WriteTemp("annotations.json", text);
  fz::CheckErrorMessage(an::ReadAnnotationsFile(path), path);
  return 0;
}
