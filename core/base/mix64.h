// SplitMix64's finaliser: a bijective 64-bit mix with good avalanche, for seeding and for
// keeping or dropping items by a hash of their index (no pattern of the order is picked out).
#pragma once

#include <cstdint>

namespace camloc {

inline uint64_t Mix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

}  // namespace camloc
