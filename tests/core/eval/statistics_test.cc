#include "core/eval/statistics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/base/status.h"

namespace camloc::eval {
namespace {

TEST(StatisticsTest, HandComputedEvenCount) {
  const Statistics s = ComputeStatistics({4, 1, 3, 2});
  EXPECT_EQ(s.count, 4u);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.median, 2.5);          // mean of the two middle values
  EXPECT_DOUBLE_EQ(s.sse, 30.0);            // 16 + 1 + 9 + 4
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(7.5));  // sqrt(30 / 4)
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(1.25));  // population: (2.25 + 0.25) * 2 / 4
  EXPECT_DOUBLE_EQ(s.min, 1.0);
  EXPECT_DOUBLE_EQ(s.max, 4.0);
  EXPECT_NEAR(s.p95, 3.85, 1e-12);  // rank 0.95 * 3 = 2.85 -> 3 + 0.85 * (4 - 3)
}

TEST(StatisticsTest, HandComputedOddCount) {
  const Statistics s = ComputeStatistics({3, 1, 2});
  EXPECT_DOUBLE_EQ(s.median, 2.0);
  EXPECT_NEAR(s.p95, 2.9, 1e-12);  // rank 1.9
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(2.0 / 3.0));
}

TEST(StatisticsTest, EmptyAndSingle) {
  EXPECT_EQ(ComputeStatistics({}).count, 0u);
  const Statistics s = ComputeStatistics({0.7});
  EXPECT_DOUBLE_EQ(s.median, 0.7);
  EXPECT_DOUBLE_EQ(s.p95, 0.7);
  EXPECT_DOUBLE_EQ(s.std, 0.0);
  EXPECT_THROW(Median({}), CheckError);
}

TEST(StatisticsTest, PercentileEnds) {
  EXPECT_DOUBLE_EQ(Percentile({5, 1, 9}, 0), 1.0);
  EXPECT_DOUBLE_EQ(Percentile({5, 1, 9}, 100), 9.0);
  EXPECT_DOUBLE_EQ(Percentile({5, 1, 9}, 50), 5.0);
  EXPECT_DOUBLE_EQ(Percentile({5, 1, 9}, 25), 3.0);
  EXPECT_THROW(Percentile({1}, 101), CheckError);
}

TEST(StatisticsTest, AverageRanksShareTies) {
  const std::vector<double> r = AverageRanks({10, 20, 20, 5});
  EXPECT_EQ(r, (std::vector<double>{2, 3.5, 3.5, 1}));
}

TEST(StatisticsTest, SpearmanKnownValue) {
  // ranks y = 1 2 3.5 5 3.5: sum dx dy = 8, sum dx^2 = 10, sum dy^2 = 9.5.
  EXPECT_NEAR(SpearmanCorrelation({1, 2, 3, 4, 5}, {5, 6, 7, 8, 7}), 8.0 / std::sqrt(95.0), 1e-15);
  // Monotone transforms keep the rank correlation at +-1.
  EXPECT_DOUBLE_EQ(SpearmanCorrelation({1, 2, 3, 4}, {1, 8, 27, 64}), 1.0);
  EXPECT_DOUBLE_EQ(SpearmanCorrelation({1, 2, 3, 4}, {0.4, 0.3, 0.2, -7}), -1.0);
  EXPECT_TRUE(std::isnan(SpearmanCorrelation({1, 2, 3}, {2, 2, 2})));
  EXPECT_TRUE(std::isnan(SpearmanCorrelation({1}, {2})));
  EXPECT_THROW(SpearmanCorrelation({1, 2}, {1}), CheckError);
}

}  // namespace
}  // namespace camloc::eval
