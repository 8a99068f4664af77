#pragma once
/// \file study_stats.hpp
/// The statistics of a comparison study's summary (docs/studies.md): per-variant descriptive
/// statistics and the paired Wilcoxon signed-rank test between two variants.
#include <cstddef>
#include <vector>

#include "inklearn/core/kinds/metric.hpp"

namespace inklearn::host::study {

/// Descriptive statistics of a sample. Quantiles interpolate linearly between order statistics
/// (numpy's default, "type 7"); `std` is the sample standard deviation (n - 1), 0 for n = 1.
/// Infinite values take part in the order statistics (a PSNR of +inf is a best case) but make
/// mean and std infinite or NaN, as arithmetic says.
struct Describe {
  std::size_t n = 0;
  double mean = 0, median = 0, q1 = 0, q3 = 0, std = 0, min = 0, max = 0;
  double iqr() const { return q3 - q1; }
};

/// \pre `values` not empty and no NaN.
Describe describe(std::vector<double> values);

/// The value at quantile p in [0, 1] of sorted values (linear interpolation).
double quantile_sorted(const std::vector<double>& sorted, double p);

/// Result of the two-sided Wilcoxon signed-rank test on paired differences.
struct Wilcoxon {
  std::size_t n = 0;      ///< pairs left after dropping zero differences
  std::size_t zeros = 0;  ///< zero differences dropped
  double w_plus = 0;      ///< sum of the ranks of the positive differences
  double w_minus = 0;     ///< sum of the ranks of the negative differences
  double statistic = 0;   ///< min(w_plus, w_minus), as scipy.stats.wilcoxon reports it
  double p_value = 1;     ///< two-sided; 1 when n = 0
  bool exact = false;     ///< exact null distribution (else normal approximation)
  double z = 0;           ///< the normal approximation's z (0 when exact)
};

/// Two-sided Wilcoxon signed-rank test of `differences` (a_i - b_i), as
/// scipy.stats.wilcoxon(d, zero_method="wilcox", correction=False, method="auto") computes it:
/// zero differences are dropped; ranks of |d| are averaged over ties; with n <= 50 and no ties
/// the exact distribution of W+ gives p = min(1, 2 P(W <= statistic)); otherwise the normal
/// approximation with the tie correction, z = (W+ - n(n+1)/4) / sqrt(n(n+1)(2n+1)/24 -
/// sum(t^3 - t)/48), p = 2 (1 - Phi(|z|)). Differences whose magnitudes agree to 1e-12
/// relative are treated as ties (floating-point noise in metric values).
Wilcoxon wilcoxon_signed_rank(const std::vector<double>& differences);

/// True when `x` is at least as good as `y` in `direction` (equal values count; NaN never).
bool at_least_as_good(double x, double y, MetricDirection direction);

/// How two variants compare on paired values (`a[i]` and `b[i]` measured on the same item and
/// seed; both vectors of one length, no NaN).
struct PairShares {
  std::size_t n = 0;
  double a_better = 0;  ///< share of pairs where a is strictly better than b
  double b_better = 0;
  double tied = 0;
  Wilcoxon test;  ///< on the differences a - b (equal values, infinities included, give 0)
};
PairShares compare_pairs(const std::vector<double>& a, const std::vector<double>& b, MetricDirection direction);

/// Share of units where a claimed ordering holds: `chain[j][u]` is the value of the j-th variant
/// (worst first) on unit u; the ordering holds on u when every variant is at least as good as
/// the one before it. 0 units give 0.
double ordering_share(const std::vector<std::vector<double>>& chain, MetricDirection direction);

}  // namespace inklearn::host::study
