#include "core/base/mix64.h"

#include <gtest/gtest.h>

#include <set>

namespace camloc {
namespace {

TEST(Mix64, IsSplitMix64) {
  // The first outputs of SplitMix64 seeded with 0 (state advanced by the golden gamma, then
  // mixed): Mix64(k * gamma) for k = 0, 1, 2.
  EXPECT_EQ(Mix64(0), 0xE220A8397B1DCDAFull);
  EXPECT_EQ(Mix64(0x9E3779B97F4A7C15ull), 0x6E789E6AA1B965F4ull);
  EXPECT_EQ(Mix64(0x3C6EF372FE94F82Aull), 0x06C45D188009454Full);
}

TEST(Mix64, NeighbouringInputsSpreadOut) {
  std::set<uint64_t> seen;
  int high = 0;
  for (uint64_t i = 0; i < 1000; ++i) {
    seen.insert(Mix64(i));
    high += Mix64(i) >> 63;
  }
  EXPECT_EQ(seen.size(), 1000u);
  EXPECT_NEAR(high, 500, 60);  // the top bit is a fair coin
}

}  // namespace
}  // namespace camloc
