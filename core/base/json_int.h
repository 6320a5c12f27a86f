// Integers out of JSON numbers (nlohmann::json) with every input defined: nlohmann's
// get<int>() casts a double like 1e300 or an int64 outside int's range without a check,
// which is undefined behaviour (found by fuzzing). Header-only; modules that read JSON
// already link nlohmann_json.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <type_traits>

namespace camloc {

// d as T when it is finite, a whole number and inside T's range; nullopt otherwise.
template <typename T>
std::optional<T> WholeNumberAs(double d) {
  static_assert(std::is_integral_v<T> && !std::is_same_v<T, bool>);
  if (!std::isfinite(d) || d != std::trunc(d)) return std::nullopt;
  // Both bounds are powers of two (or 0), exact as doubles: [lo, hi).
  const double lo = static_cast<double>(std::numeric_limits<T>::min());
  const double hi = 2.0 * static_cast<double>(std::numeric_limits<T>::max() / 2 + 1);
  if (d < lo || d >= hi) return std::nullopt;
  return static_cast<T>(d);
}

// The JSON number j as T. Throws nlohmann's type_error (not a number) or out_of_range (a
// fraction, or outside T's range), so callers that catch json::exception report it.
template <typename T>
T JsonInt(const nlohmann::json& j) {
  static_assert(std::is_integral_v<T> && !std::is_same_v<T, bool>);
  using Limits = std::numeric_limits<T>;
  if (j.is_number_unsigned()) {
    const uint64_t v = j.get<uint64_t>();
    if (v <= static_cast<uint64_t>(Limits::max())) return static_cast<T>(v);
  } else if (j.is_number_integer()) {
    const int64_t v = j.get<int64_t>();
    bool fits;
    if constexpr (std::is_signed_v<T>) {
      fits = v >= static_cast<int64_t>(Limits::min()) && v <= static_cast<int64_t>(Limits::max());
    } else {
      fits = v >= 0 && static_cast<uint64_t>(v) <= static_cast<uint64_t>(Limits::max());
    }
    if (fits) return static_cast<T>(v);
  } else if (j.is_number_float()) {
    if (auto v = WholeNumberAs<T>(j.get<double>())) return *v;
  } else {
    throw nlohmann::json::type_error::create(302, std::string("type must be number, but is ") + j.type_name(),
                                             nullptr);
  }
  throw nlohmann::json::out_of_range::create(406, "number " + j.dump() + " is not a whole number in range", nullptr);
}

}  // namespace camloc
