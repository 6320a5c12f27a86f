// Shared by the fuzz harnesses in fuzz/targets/: temporary input files (camloc's parsers take
// paths) and the checks of the error contract every parser promises: bad input gives an
// error with a message, never a crash, an exception or a hang.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <utility>

namespace camloc::fuzz {

// One folder per process, in /dev/shm (memory) when it exists, removed at exit. The path is
// never destroyed, so the exit handler can still use it after static destructors ran.
inline const std::string& TempDir() {
  static const std::string* const dir = [] {
    namespace fs = std::filesystem;
    std::error_code ec;
    const fs::path base = fs::is_directory("/dev/shm", ec) ? fs::path("/dev/shm") : fs::temp_directory_path();
    const fs::path d = base / ("camloc-fuzz-" + std::to_string(::getpid()));
    fs::create_directories(d, ec);
    if (ec) {
      std::fprintf(stderr, "fuzz: cannot create %s: %s\n", d.c_str(), ec.message().c_str());
      std::abort();
    }
    auto* path = new std::string(d.string());
    std::atexit([] {
      std::error_code e;
      std::filesystem::remove_all(TempDir(), e);
    });
    return path;
  }();
  return *dir;
}

// Writes `data` to TempDir()/relative (parent folders created) and returns the path.
inline std::string WriteTemp(const std::string& relative, std::string_view data) {
  namespace fs = std::filesystem;
  const fs::path p = fs::path(TempDir()) / relative;
  std::error_code ec;
  fs::create_directories(p.parent_path(), ec);
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  f.write(data.data(), static_cast<std::streamsize>(data.size()));
  f.close();
  if (!f) {
    std::fprintf(stderr, "fuzz: cannot write %s\n", p.c_str());
    std::abort();  // a broken environment, not a finding
  }
  return p.string();
}

inline std::string_view AsText(const uint8_t* data, size_t size) {
  return std::string_view(reinterpret_cast<const char*>(data), size);
}

// Inputs that feed two files are the two parts around the first "\n----\n" (the second
// part is empty when there is none).
constexpr std::string_view kSeparator = "\n----\n";
inline std::pair<std::string_view, std::string_view> SplitTwo(std::string_view text) {
  const size_t at = text.find(kSeparator);
  if (at == std::string_view::npos) return {text, std::string_view()};
  return {text.substr(0, at), text.substr(at + kSeparator.size())};
}

// A broken promise of the parser's contract: reported like a crash.
[[noreturn]] inline void Violation(const std::string& what) {
  std::fprintf(stderr, "fuzz: contract violated: %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
}

// An error result must say why, and (for parsers of files) name the file.
template <typename R>
void CheckErrorMessage(const R& result, const std::string& must_mention = "") {
  if (result.ok()) return;
  if (result.message().empty()) Violation("error without a message");
  if (!must_mention.empty() && result.message().find(must_mention) == std::string::npos)
    Violation("error message does not name '" + must_mention + "': " + result.message());
}

}  // namespace camloc::fuzz
