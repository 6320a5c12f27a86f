#include "core/base/resources.h"

#include <cstdlib>
#include <filesystem>
#include <system_error>

#ifndef CAMLOC_SOURCE_RESOURCE_DIR
#define CAMLOC_SOURCE_RESOURCE_DIR ""
#endif

namespace camloc {
namespace fs = std::filesystem;

namespace internal {

namespace {
bool IsDir(const fs::path& p) {
  std::error_code ec;
  return !p.empty() && fs::is_directory(p, ec);
}
}  // namespace

std::string ResolveResourceDir(const char* env, const std::string& exe_path,
                               const std::string& source_resource_dir) {
  if (env != nullptr && *env != '\0' && IsDir(env)) return fs::path(env).lexically_normal().string();
  if (!exe_path.empty()) {
    const fs::path installed = fs::path(exe_path).parent_path() / ".." / "share" / "camloc";
    if (IsDir(installed)) return installed.lexically_normal().string();
  }
  if (IsDir(source_resource_dir)) return fs::path(source_resource_dir).lexically_normal().string();
  return "";
}

std::string ExecutablePath() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : p.string();
}

}  // namespace internal

std::string ResourceDir() {
  return internal::ResolveResourceDir(std::getenv("CAMLOC_RESOURCE_DIR"), internal::ExecutablePath(),
                                      CAMLOC_SOURCE_RESOURCE_DIR);
}

std::string ResourcePath(const std::string& relative) {
  const std::string dir = ResourceDir();
  if (dir.empty()) return "";
  return (fs::path(dir) / relative).string();
}

}  // namespace camloc
