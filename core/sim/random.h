// Counter-based random numbers for the simulator: every value is a pure function of
// (seed, stream, index), so results never depend on thread scheduling or call order.
#pragma once

#include <cmath>
#include <cstdint>

#include "core/base/mix64.h"

namespace camloc::sim {

using camloc::Mix64;

inline uint64_t HashCombine(uint64_t a, uint64_t b) { return Mix64(a ^ (Mix64(b) + 0x632BE59BD9B4E019ull)); }
inline uint64_t HashOf(uint64_t a, uint64_t b, uint64_t c) { return HashCombine(HashCombine(a, b), c); }

// Uniform in [0, 1) from 53 bits of a hash.
inline double ToUnit(uint64_t h) { return static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0); }

// A small sequential generator for the scene builders (single-threaded code only).
class Rng {
 public:
  explicit Rng(uint64_t seed) : state_(Mix64(seed)) {}
  uint64_t Next() { return Mix64(state_++); }
  double Uniform() { return ToUnit(Next()); }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  int UniformInt(int lo, int hi_inclusive) {
    return lo + static_cast<int>(Next() % static_cast<uint64_t>(hi_inclusive - lo + 1));
  }
  bool Bernoulli(double p) { return Uniform() < p; }
  double Normal() {
    double u1 = Uniform();
    if (u1 < 1e-300) u1 = 1e-300;
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * Uniform());
  }

 private:
  uint64_t state_;
};

// Standard normal from a hash (Box–Muller on two derived uniforms).
inline double NormalFromHash(uint64_t h) {
  double u1 = ToUnit(Mix64(h));
  if (u1 < 1e-300) u1 = 1e-300;
  const double u2 = ToUnit(Mix64(h ^ 0xD1B54A32D192ED03ull));
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}

}  // namespace camloc::sim
