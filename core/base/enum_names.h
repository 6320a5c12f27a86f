// Names of enum values for command lines, files and messages: one table per enum instead of
// a switch and a parser that must be kept in step.
//
//   constexpr EnumName<Fusion> kFusionNames[] = {
//       {Fusion::kBest, "best"}, {Fusion::kMean, "mean"}, {Fusion::kMean, "average"}};
//   NameOf(kFusionNames, Fusion::kMean)            -> "mean"
//   ParseName(kFusionNames, "average", "fusion")  -> Fusion::kMean
//   ParseName(kFusionNames, "max", "fusion")      -> error "unknown fusion 'max' (expected best or mean)"
//
// The first entry of a value is its name; later entries of the same value are aliases that
// parsing accepts and messages do not list.
#pragma once

#include <cctype>
#include <cstddef>
#include <string>
#include <string_view>

#include "core/base/status.h"

namespace camloc {

template <typename E>
struct EnumName {
  E value;
  const char* name;
};

enum class NameCase { kExact, kIgnore };

// The table's name of `value`, or "unknown" for a value the table lacks.
template <typename E, std::size_t N>
const char* NameOf(const EnumName<E> (&table)[N], E value) {
  for (const auto& entry : table)
    if (entry.value == value) return entry.name;
  return "unknown";
}

// "a, b or c": the names (not the aliases) of the table, for messages.
template <typename E, std::size_t N>
std::string ListNames(const EnumName<E> (&table)[N]) {
  std::string out;
  std::size_t listed = 0, total = 0;
  for (std::size_t i = 0; i < N; ++i) {
    bool alias = false;
    for (std::size_t j = 0; j < i; ++j) alias = alias || table[j].value == table[i].value;
    if (!alias) ++total;
  }
  for (std::size_t i = 0; i < N; ++i) {
    bool alias = false;
    for (std::size_t j = 0; j < i; ++j) alias = alias || table[j].value == table[i].value;
    if (alias) continue;
    if (listed > 0) out += listed + 1 == total ? " or " : ", ";
    out += table[i].name;
    ++listed;
  }
  return out;
}

// The value named `name` (or one of its aliases); otherwise an error
// "unknown <what> '<name>' (expected <names>)".
template <typename E, std::size_t N>
Result<E> ParseName(const EnumName<E> (&table)[N], std::string_view name, std::string_view what,
                    NameCase name_case = NameCase::kExact) {
  auto same = [name_case](std::string_view a, std::string_view b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i) {
      const unsigned char x = static_cast<unsigned char>(a[i]), y = static_cast<unsigned char>(b[i]);
      if (name_case == NameCase::kIgnore ? std::tolower(x) != std::tolower(y) : x != y) return false;
    }
    return true;
  };
  for (const auto& entry : table)
    if (same(name, entry.name)) return entry.value;
  return Result<E>::Error("unknown " + std::string(what) + " '" + std::string(name) + "' (expected " +
                          ListNames(table) + ")");
}

}  // namespace camloc
