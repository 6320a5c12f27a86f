#include "core/base/memory.h"

#include <cstdlib>
#include <cstring>
#include <mutex>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace camloc {

namespace {
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAsan = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kAsan = true;
#else
constexpr bool kAsan = false;
#endif
#else
constexpr bool kAsan = false;
#endif

struct Outcome {
  bool applied = false;
  std::string why;
};

Outcome Apply() {
  Outcome o;
  if (kAsan) {
    o.why = "AddressSanitizer replaces the allocator";
    return o;
  }
#if defined(__GLIBC__)
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  if ((tunables != nullptr && std::strstr(tunables, "glibc.malloc.") != nullptr) ||
      std::getenv("MALLOC_MMAP_THRESHOLD_") != nullptr || std::getenv("MALLOC_TRIM_THRESHOLD_") != nullptr) {
    o.why = "the environment sets glibc's malloc tunables";
    return o;
  }
  // Setting either fixes both (glibc stops adapting the mmap threshold).
  const bool mmap_ok = mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024) == 1;
  const bool trim_ok = mallopt(M_TRIM_THRESHOLD, 512 * 1024 * 1024) == 1;
  o.applied = mmap_ok && trim_ok;
  if (!o.applied) o.why = "mallopt refused the thresholds";
#else
  o.why = "the C library is not glibc";
#endif
  return o;
}
}  // namespace

bool RetainFreedMemory(std::string* why) {
  static std::once_flag once;
  static Outcome outcome;
  std::call_once(once, [] { outcome = Apply(); });
  if (why != nullptr) *why = outcome.why;
  return outcome.applied;
}

}  // namespace camloc
