// The annotations.json sidecar (schema in the README, "Failure-case annotations") and CSV export.
//
//   {
//     "version": 1,
//     "tags": ["lighting change", ...],              // vocabulary, display order
//     "frames": [                                    // increasing frame, no duplicates
//       {"frame": 12, "tags": ["occlusion"], "severity": 2, "note": "bus", "bookmark": true}
//     ],
//     "dismissed_suggestions": [5, 17]               // optional
//   }
//
// In a frame only "frame" is required; "tags" (default []), "severity" (0..3 or "none",
// "low", "medium", "high"; default 0), "note" (default "") and "bookmark" (default false)
// are optional. Unknown keys are ignored (kept out of the model, so they are lost when the
// file is saved again). A file whose "version" is newer than kAnnotationsVersion is refused.
#pragma once

#include <string>

#include "core/annotate/annotation_set.h"
#include "core/base/status.h"

namespace camloc::annotate {

constexpr int kAnnotationsVersion = 1;
constexpr const char* kAnnotationsFileName = "annotations.json";

// Why a file could not be loaded, so that a caller can offer the right choice.
enum class LoadErrorKind {
  kNone,
  kMissing,       // no such file (a new sequence: start empty)
  kUnreadable,    // I/O error
  kMalformed,     // not JSON (message has the byte offset, line and column)
  kSchema,        // JSON, but a field has the wrong type or value
  kNewerVersion,  // written by a newer camloc
};

// Pretty-printed (2-space indent), ending in a newline. Deterministic for equal sets.
std::string AnnotationsToJson(const AnnotationSet& set);

// Parses `text`; `source` names it in messages (the file path). `kind` (optional) receives
// why it failed.
Result<AnnotationSet> AnnotationsFromJson(const std::string& text, const std::string& source,
                                          LoadErrorKind* kind = nullptr);

Result<AnnotationSet> ReadAnnotationsFile(const std::string& path, LoadErrorKind* kind = nullptr);

// One row per annotated frame matching `filter`:
//   frame,severity,bookmark,tags,note
// tags joined with ';'; fields quoted per RFC 4180 where needed.
std::string AnnotationsToCsv(const AnnotationSet& set, const AnnotationFilter& filter = {});

// The JSON of the frames matching `filter` only (same schema; vocabulary and dismissed kept).
std::string AnnotationsToJson(const AnnotationSet& set, const AnnotationFilter& filter);

}  // namespace camloc::annotate
