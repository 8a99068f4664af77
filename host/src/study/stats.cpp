#include "inklearn/host/study_stats.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace inklearn::host::study {
namespace {

constexpr std::size_t kExactLimit = 50;

bool same_magnitude(double a, double b) {
  return a == b || std::fabs(a - b) <= 1e-12 * std::max(std::fabs(a), std::fabs(b));
}

// P(W+ <= w) under the null for n untied ranks 1..n: counts of subsets with each rank sum.
double exact_cdf(std::size_t n, double w) {
  const std::size_t max_sum = n * (n + 1) / 2;
  std::vector<double> count(max_sum + 1, 0.0);
  count[0] = 1.0;
  for (std::size_t r = 1; r <= n; ++r)
    for (std::size_t s = max_sum; s >= r; --s) count[s] += count[s - r];
  const double total = std::ldexp(1.0, static_cast<int>(n));
  double below = 0.0;
  for (std::size_t s = 0; s <= max_sum && static_cast<double>(s) <= w + 1e-9; ++s) below += count[s];
  return below / total;
}

}  // namespace

double quantile_sorted(const std::vector<double>& sorted, double p) {
  const double h = p * static_cast<double>(sorted.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  const double frac = h - static_cast<double>(lo);
  if (frac == 0.0 || sorted[lo] == sorted[hi]) return sorted[lo];
  return sorted[lo] + frac * (sorted[hi] - sorted[lo]);
}

Describe describe(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  Describe d;
  d.n = values.size();
  d.min = values.front();
  d.max = values.back();
  d.median = quantile_sorted(values, 0.5);
  d.q1 = quantile_sorted(values, 0.25);
  d.q3 = quantile_sorted(values, 0.75);
  d.mean = std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(d.n);
  if (d.n > 1) {
    double ss = 0.0;
    for (double v : values) ss += (v - d.mean) * (v - d.mean);
    d.std = std::sqrt(ss / static_cast<double>(d.n - 1));
  }
  return d;
}

Wilcoxon wilcoxon_signed_rank(const std::vector<double>& differences) {
  Wilcoxon w;
  std::vector<double> d;
  for (double x : differences) {
    if (x == 0.0)
      ++w.zeros;
    else
      d.push_back(x);
  }
  w.n = d.size();
  if (w.n == 0) return w;
  std::vector<std::size_t> order(w.n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return std::fabs(d[a]) < std::fabs(d[b]); });
  // Average ranks over groups of equal magnitude; collect the tie sizes.
  std::vector<double> rank(w.n);
  double tie_term = 0.0;
  bool ties = false;
  for (std::size_t i = 0; i < w.n;) {
    std::size_t j = i + 1;
    while (j < w.n && same_magnitude(std::fabs(d[order[j]]), std::fabs(d[order[i]]))) ++j;
    const double average = 0.5 * static_cast<double>(i + 1 + j);  // mean of ranks i+1 .. j
    for (std::size_t k = i; k < j; ++k) rank[order[k]] = average;
    const auto t = static_cast<double>(j - i);
    if (j - i > 1) ties = true;
    tie_term += t * t * t - t;
    i = j;
  }
  for (std::size_t i = 0; i < w.n; ++i) (d[i] > 0 ? w.w_plus : w.w_minus) += rank[i];
  w.statistic = std::min(w.w_plus, w.w_minus);
  const auto n = static_cast<double>(w.n);
  if (w.n <= kExactLimit && !ties && w.zeros == 0) {
    w.exact = true;
    w.p_value = std::min(1.0, 2.0 * exact_cdf(w.n, w.statistic));
    return w;
  }
  const double mean = n * (n + 1.0) / 4.0;
  const double var = n * (n + 1.0) * (2.0 * n + 1.0) / 24.0 - tie_term / 48.0;
  if (var <= 0.0) return w;  // every difference tied: no evidence either way
  w.z = (w.w_plus - mean) / std::sqrt(var);
  w.p_value = std::min(1.0, std::erfc(std::fabs(w.z) / std::sqrt(2.0)));
  return w;
}

bool at_least_as_good(double x, double y, MetricDirection direction) {
  return direction == MetricDirection::kHigherIsBetter ? x >= y : x <= y;
}

PairShares compare_pairs(const std::vector<double>& a, const std::vector<double>& b, MetricDirection direction) {
  PairShares s;
  s.n = a.size();
  if (s.n == 0) return s;
  std::vector<double> d;
  std::size_t a_better = 0, b_better = 0;
  for (std::size_t i = 0; i < s.n; ++i) {
    d.push_back(a[i] == b[i] ? 0.0 : a[i] - b[i]);
    if (a[i] == b[i]) continue;
    (at_least_as_good(a[i], b[i], direction) ? a_better : b_better) += 1;
  }
  const auto n = static_cast<double>(s.n);
  s.a_better = static_cast<double>(a_better) / n;
  s.b_better = static_cast<double>(b_better) / n;
  s.tied = static_cast<double>(s.n - a_better - b_better) / n;
  s.test = wilcoxon_signed_rank(d);
  return s;
}

double ordering_share(const std::vector<std::vector<double>>& chain, MetricDirection direction) {
  if (chain.empty() || chain.front().empty()) return 0.0;
  const std::size_t units = chain.front().size();
  std::size_t holds = 0;
  for (std::size_t u = 0; u < units; ++u) {
    bool ok = true;
    for (std::size_t j = 1; j < chain.size() && ok; ++j) ok = at_least_as_good(chain[j][u], chain[j - 1][u], direction);
    holds += ok ? 1 : 0;
  }
  return static_cast<double>(holds) / static_cast<double>(units);
}

}  // namespace inklearn::host::study
