#include "core/base/openmp_wait.h"

#include <cerrno>
#include <cstdlib>
#include <cstring>

#if defined(__linux__)
#include <unistd.h>
#endif

namespace camloc {

bool RestartWithShortOpenMpSpin(char** argv, std::string* why) {
  const auto say = [why](std::string reason) {
    if (why) *why = std::move(reason);
    return false;
  };
  for (const char* name : {"OMP_WAIT_POLICY", "GOMP_SPINCOUNT"})
    if (const char* set = std::getenv(name)) return say(std::string(name) + " is set (" + set + ")");
#if defined(__linux__)
  if (argv == nullptr || argv[0] == nullptr) return say("no arguments to restart with");
  if (::setenv("GOMP_SPINCOUNT", kOpenMpSpinCount, 1) != 0) return say(std::string("setenv: ") + std::strerror(errno));
  // The program's own path, so that ps and top show its name (exec of /proc/self/exe would
  // show "exe"); /proc/self/exe itself when the file was replaced since it started.
  std::string self = "/proc/self/exe";
  char path[4096];
  const ssize_t n = ::readlink("/proc/self/exe", path, sizeof path - 1);
  if (n > 0) {
    const std::string resolved(path, static_cast<size_t>(n));
    const std::string deleted = " (deleted)";
    if (resolved.size() < deleted.size() ||
        resolved.compare(resolved.size() - deleted.size(), deleted.size(), deleted) != 0)
      self = resolved;
  }
  ::execv(self.c_str(), argv);
  const int err = errno;
  ::unsetenv("GOMP_SPINCOUNT");  // this process keeps libgomp's default; so do its children
  return say("exec " + self + ": " + std::strerror(err));
#else
  return say("not Linux");
#endif
}

std::string OpenMpWaitSettings() {
  std::string out;
  for (const char* name : {"OMP_WAIT_POLICY", "GOMP_SPINCOUNT"}) {
    const char* v = std::getenv(name);
    if (!out.empty()) out += ' ';
    out += std::string(name) + "=" + (v ? v : "unset");
  }
  return out;
}

}  // namespace camloc
