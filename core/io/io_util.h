// Helpers shared by the loaders and writers of core/io (not part of the public API).
#pragma once

#include <cstdint>
#include <functional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "core/base/status.h"

namespace camloc::io::internal {

// Lower-case extension with the dot (".pcd"), or "" when there is none.
std::string Extension(const std::string& path);

// Reads a whole file into `out`. Errors name the file.
Status ReadFileToString(const std::string& path, std::string* out);

// Writes through a temporary file in the same directory, flushed and fsync'ed, then renamed
// over `path`, so that readers see either the old file or the complete new one. `write`
// fills the stream; when it returns an error (or the stream fails) the temporary is removed
// and `path` is left untouched.
Status WriteFileAtomic(const std::string& path,
                       const std::function<Status(std::ostream&)>& write, bool binary = false);
// For writers that insist on writing to a path themselves (PCL, OpenCV): `write` writes to
// the temporary path it is given; it is then fsync'ed and renamed over `path`.
Status WriteViaTempPath(const std::string& path,
                        const std::function<Status(const std::string& tmp_path)>& write);

// Splits on any of the characters in `delims`, dropping empty tokens.
std::vector<std::string_view> Split(std::string_view s, std::string_view delims);
// Splits on commas, keeping empty fields, trimming spaces around each.
std::vector<std::string_view> SplitCsv(std::string_view s);
std::string_view Trim(std::string_view s);

// Whole-token numeric parsing (locale independent); false when `s` is not entirely a number.
// ParseDouble accepts "nan"/"inf"; callers check finiteness themselves so that they can say
// so in their message.
bool ParseDouble(std::string_view s, double* v);
bool ParseInt64(std::string_view s, int64_t* v);

// "'abc'" with control characters escaped and long tokens shortened, for messages.
std::string Quote(std::string_view s);

// Iterates over lines, counting from 1, handling "\n" and "\r\n".
class LineReader {
 public:
  explicit LineReader(std::string_view text) : text_(text) {}
  // False at the end. `line` excludes the line terminator.
  bool Next(std::string_view* line);
  int line_number() const { return line_number_; }
  size_t offset() const { return line_start_; }  // byte offset of the current line

 private:
  std::string_view text_;
  size_t pos_ = 0;
  size_t line_start_ = 0;
  int line_number_ = 0;
};

}  // namespace camloc::io::internal
