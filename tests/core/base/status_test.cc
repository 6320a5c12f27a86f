#include "core/base/status.h"

#include <gtest/gtest.h>

#include <string>
#include <type_traits>
#include <vector>

#include "core/base/parallel.h"
#include "core/base/progress.h"

namespace camloc {
namespace {

Result<int> ParsePositive(int v) {
  if (v <= 0) return Result<int>::Error("value must be positive, got " + std::to_string(v));
  return v;
}

Status UsesReturnIfError(int v, int* out) {
  auto r = ParsePositive(v);
  CAMLOC_RETURN_IF_ERROR(r);
  *out = *r;
  return Status::Ok();
}

TEST(StatusTest, ResultCarriesValueOrMessage) {
  auto ok = ParsePositive(3);
  ASSERT_TRUE(ok.ok());
  EXPECT_EQ(*ok, 3);
  auto bad = ParsePositive(-1);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.message(), "value must be positive, got -1");
  EXPECT_THROW(bad.value(), std::logic_error);
  int out = 0;
  EXPECT_FALSE(UsesReturnIfError(-2, &out).ok());
  EXPECT_EQ(out, 0);
  EXPECT_TRUE(UsesReturnIfError(5, &out).ok());
  EXPECT_EQ(out, 5);
}

// A temporary Result hands its value over by value: a range-for over a member of
// Make().value() (or a reference bound to *Make()) keeps the value alive, where a reference
// into the destroyed Result would dangle.
Result<std::vector<std::string>> Words() { return std::vector<std::string>{"first", "refine", "forward"}; }

TEST(StatusTest, TemporaryResultGivesItsValueByValue) {
  static_assert(std::is_same_v<decltype(Words().value()), std::vector<std::string>>);
  static_assert(std::is_same_v<decltype(*Words()), std::vector<std::string>>);
  Result<std::vector<std::string>> kept = Words();
  static_assert(std::is_same_v<decltype(kept.value()), std::vector<std::string>&>);
  std::string joined;
  for (const std::string& w : Words().value()) joined += w + " ";
  const auto& held = *Words();
  EXPECT_EQ(joined, "first refine forward ");
  EXPECT_EQ(held.size(), 3u);
  // Moving out of a named Result leaves it holding a moved-from value, still ok().
  const std::vector<std::string> taken = std::move(kept).value();
  EXPECT_EQ(taken.size(), 3u);
  EXPECT_TRUE(kept.ok());
  EXPECT_THROW(Result<int>::Error("no").value(), std::logic_error);
}

TEST(StatusTest, CheckThrowsWithMessage) {
  try {
    CAMLOC_CHECK(1 + 1 == 3, "arithmetic is ", "broken");
    FAIL();
  } catch (const CheckError& e) {
    EXPECT_NE(std::string(e.what()).find("arithmetic is broken"), std::string::npos);
  }
}

TEST(ParallelTest, CoversEveryIndexOnce) {
  std::vector<int> hits(1001, 0);
  ParallelFor(1001, 4, [&](int64_t b, int64_t e, int) {
    for (int64_t i = b; i < e; ++i) hits[i]++;
  });
  for (int h : hits) EXPECT_EQ(h, 1);
}

TEST(ProgressTest, FormatDuration) {
  EXPECT_EQ(FormatDuration(12.34), "12.3s");
  EXPECT_EQ(FormatDuration(185), "3m05s");
  EXPECT_EQ(FormatDuration(3720), "1h02m");
}

TEST(ProgressTest, RemainingTimeCountsFromTheFirstReport) {
  EXPECT_DOUBLE_EQ(EstimateRemainingSeconds(10, 0, 25, 100), 30);
  // Resumed at 13,000 of 40,000: 500 units in 10 s leave 26,500 units, 530 s.
  EXPECT_DOUBLE_EQ(EstimateRemainingSeconds(10, 13000, 13500, 40000), 530);
  EXPECT_DOUBLE_EQ(EstimateRemainingSeconds(10, 0, 100, 100), 0);
  EXPECT_LT(EstimateRemainingSeconds(10, 13000, 13000, 40000), 0);  // no progress yet
  EXPECT_LT(EstimateRemainingSeconds(0, 0, 5, 100), 0);
  EXPECT_LT(EstimateRemainingSeconds(10, 0, 5, 0), 0);              // unknown total
}

TEST(ProgressTest, RemainingTimeFollowsTheRecentRate) {
  RecentRate r(60);
  EXPECT_LT(r.Remaining(1000), 0);
  r.Add(0, 0);
  EXPECT_LT(r.Remaining(1000), 0);  // one sample: no rate yet
  // A slow first minute (1 unit/s), then 10 units/s: the ETA follows the fast rate once the
  // slow part has left the window.
  for (int t = 1; t <= 60; ++t) r.Add(t, t);
  EXPECT_DOUBLE_EQ(r.Remaining(1000), 940);
  for (int t = 61; t <= 130; ++t) r.Add(t, 60 + 10 * (t - 60));
  // done 760 at 130 s; the anchor is the sample at 70 s (160 done): 600 units in 60 s.
  EXPECT_DOUBLE_EQ(r.Remaining(1000), 24);
  // A new phase (fewer units done) starts afresh.
  r.Add(131, 5);
  EXPECT_LT(r.Remaining(1000), 0);
  r.Add(141, 105);
  EXPECT_DOUBLE_EQ(r.Remaining(1000), 89.5);
}

}  // namespace
}  // namespace camloc
