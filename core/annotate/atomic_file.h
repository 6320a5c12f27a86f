// Crash-safe replacement of a small file: write a temporary file in the same directory,
// fflush + fsync it, rename it over the target, fsync the directory. A reader (or the next
// start after a kill or power cut at any moment) sees either the old file or the complete
// new one, never a torn mix. The temporary is named ".<name>.tmp.<pid>.<n>"; one left
// behind by a killed process is removed by RemoveStaleTemporaries.
#pragma once

#include <string>

#include "core/base/status.h"

namespace camloc::annotate {

// Replaces `path` by `contents` atomically. On failure `path` is untouched and the
// temporary removed; the message names the file and the failing step.
Status WriteFileAtomic(const std::string& path, const std::string& contents);

// Removes the temporaries of `path` left by processes that no longer run. Returns how many.
int RemoveStaleTemporaries(const std::string& path);

// Reads a whole file; errors name it.
Status ReadWholeFile(const std::string& path, std::string* out);

}  // namespace camloc::annotate
