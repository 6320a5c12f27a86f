// Summary statistics of error vectors, defined as evo and numpy define them so that
// camloc's numbers can be compared with evo's on the same files.
//
//  * rmse   = sqrt(mean(e^2))           (evo/core/metrics.py, PE.get_statistic)
//  * sse    = sum(e^2)
//  * mean, min, max
//  * median = numpy.median: the mean of the two middle values when the count is even
//  * std    = numpy.std: the population standard deviation (divides by n, not n - 1)
//  * p95    = numpy.percentile(e, 95) with numpy's default "linear" method:
//             the value at fractional rank 0.95 * (n - 1), interpolated linearly.
#pragma once

#include <cstddef>
#include <vector>

namespace camloc::eval {

struct Statistics {
  size_t count = 0;
  double rmse = 0;
  double mean = 0;
  double median = 0;
  double std = 0;  // population standard deviation
  double min = 0;
  double max = 0;
  double sse = 0;
  double p95 = 0;
};

// Statistics of `values`; all zero (count 0) when `values` is empty.
Statistics ComputeStatistics(const std::vector<double>& values);

// numpy.percentile(values, q) with the "linear" method; q in [0, 100].
// Precondition: values non-empty, 0 <= q <= 100.
double Percentile(std::vector<double> values, double q);

// numpy.median(values). Precondition: values non-empty.
double Median(std::vector<double> values);

// Ranks 1..n of `values`, ties given the mean of the ranks they span
// (scipy.stats.rankdata, method "average").
std::vector<double> AverageRanks(const std::vector<double>& values);

// Pearson correlation of x and y; NaN when either has zero variance or fewer than 2
// values. Precondition: x.size() == y.size().
double PearsonCorrelation(const std::vector<double>& x, const std::vector<double>& y);

// Spearman rank correlation (Pearson correlation of the average ranks, as
// scipy.stats.spearmanr computes it); NaN when undefined (constant input, n < 2).
// Precondition: x.size() == y.size().
double SpearmanCorrelation(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace camloc::eval
