// Summary statistics of comparison studies: quantiles, the Wilcoxon signed-rank test against
// scipy.stats.wilcoxon (scipy 1.10, values in the comments), pair shares and ordering shares.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <vector>

#include "inklearn/host/study_stats.hpp"

using namespace inklearn::host::study;
using inklearn::MetricDirection;

TEST_CASE("study stats: describe gives numpy's linear quantiles and the sample std") {
  const Describe d = describe({4.0, 1.0, 3.0, 2.0, 10.0});
  CHECK(d.n == 5);
  CHECK(d.median == 3.0);
  CHECK(d.q1 == 2.0);  // numpy.percentile([1,2,3,4,10], 25) = 2
  CHECK(d.q3 == 4.0);
  CHECK(d.mean == Approx(4.0));
  CHECK(d.std == Approx(std::sqrt(12.5)));  // squared deviations 9 + 4 + 1 + 0 + 36 = 50, n - 1 = 4
  const Describe even = describe({1.0, 2.0, 3.0, 4.0});
  CHECK(even.median == 2.5);
  CHECK(even.q1 == Approx(1.75));
  CHECK(even.q3 == Approx(3.25));
  CHECK(describe({7.0}).std == 0.0);
  const double inf = std::numeric_limits<double>::infinity();
  const Describe with_inf = describe({1.0, inf, 2.0});
  CHECK(with_inf.median == 2.0);
  CHECK(with_inf.max == inf);
}

TEST_CASE("study stats: exact Wilcoxon p for small samples without ties") {
  // scipy.stats.wilcoxon([1.5, -0.5, 2, 3.25, -1, 4, 0.75, 2.5]) -> statistic 4.0, p 0.0546875
  // (by hand: W- = 1 + 3; 7 of the 256 sign patterns have W <= 4; p = 2 * 7 / 256).
  const Wilcoxon w = wilcoxon_signed_rank({1.5, -0.5, 2.0, 3.25, -1.0, 4.0, 0.75, 2.5});
  CHECK(w.exact);
  CHECK(w.n == 8);
  CHECK(w.w_minus == 4.0);
  CHECK(w.w_plus == 32.0);
  CHECK(w.statistic == 4.0);
  CHECK(w.p_value == Approx(0.0546875).epsilon(1e-12));
  // scipy: [0.1, ..., 0.7, -0.8, 0.9, 1.0] -> statistic 8.0, p 0.048828125
  const Wilcoxon v = wilcoxon_signed_rank({0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, -0.8, 0.9, 1.0});
  CHECK(v.statistic == 8.0);
  CHECK(v.p_value == Approx(0.048828125).epsilon(1e-12));
  // All positive: the most extreme pattern, p = 2 / 2^n.
  CHECK(wilcoxon_signed_rank({1, 2, 3, 4, 5}).p_value == Approx(2.0 / 32.0));
  // The centre of the distribution gives p = 1.
  CHECK(wilcoxon_signed_rank({1, -2, -3, 4}).p_value == Approx(1.0));
}

TEST_CASE("study stats: Wilcoxon with ties and zeros uses the corrected normal approximation") {
  // scipy.stats.wilcoxon([1, 1, -1, 2, 2, 0, 3, -3, 4, 0, 5, 1.5]) (zeros dropped, tie correction)
  // -> statistic 9.5, p 0.06548681808490474
  const Wilcoxon w = wilcoxon_signed_rank({1, 1, -1, 2, 2, 0, 3, -3, 4, 0, 5, 1.5});
  CHECK_FALSE(w.exact);
  CHECK(w.zeros == 2);
  CHECK(w.n == 10);
  CHECK(w.statistic == 9.5);
  CHECK(w.p_value == Approx(0.06548681808490474).epsilon(1e-10));
  // W+ = 45.5; ties of |d|: three 1s, two 2s, two 3s: sum(t^3 - t) = 24 + 6 + 6.
  CHECK(w.z == Approx((45.5 - 27.5) / std::sqrt(96.25 - 36.0 / 48.0)).epsilon(1e-12));
}

TEST_CASE("study stats: Wilcoxon on more than 50 pairs uses the normal approximation") {
  // scipy.stats.wilcoxon(d, method="approx") on d_i = ((37 i mod 23) - 9.5) / 3 + 0.4, i < 60
  // -> statistic 551.0, p 0.007357518745041829. The differences are recomputed with the same
  // floating-point expression, so equal magnitudes tie exactly as in numpy.
  std::vector<double> d;
  for (int i = 0; i < 60; ++i) d.push_back(((i * 37) % 23 - 9.5) / 3.0 + 0.4);
  const Wilcoxon w = wilcoxon_signed_rank(d);
  CHECK_FALSE(w.exact);
  CHECK(w.statistic == 551.0);
  CHECK(w.p_value == Approx(0.007357518745041829).epsilon(1e-9));
}

TEST_CASE("study stats: degenerate Wilcoxon inputs") {
  const Wilcoxon none = wilcoxon_signed_rank({0.0, 0.0});
  CHECK(none.n == 0);
  CHECK(none.p_value == 1.0);
  CHECK(wilcoxon_signed_rank({}).p_value == 1.0);
  CHECK(wilcoxon_signed_rank({-2.5}).p_value == Approx(1.0));  // one pair: 2 * P(W <= 0) = 1
}

TEST_CASE("study stats: pair shares respect the metric's direction") {
  const std::vector<double> a = {10, 12, 11, 9, 13}, b = {9, 12, 10, 11, 12};
  const PairShares higher = compare_pairs(a, b, MetricDirection::kHigherIsBetter);
  CHECK(higher.n == 5);
  CHECK(higher.a_better == Approx(0.6));
  CHECK(higher.b_better == Approx(0.2));
  CHECK(higher.tied == Approx(0.2));
  CHECK(higher.test.n == 4);  // the tie is a zero difference, dropped
  const PairShares lower = compare_pairs(a, b, MetricDirection::kLowerIsBetter);
  CHECK(lower.a_better == Approx(0.2));
  CHECK(lower.b_better == Approx(0.6));
  CHECK(lower.test.p_value == higher.test.p_value);
  const double inf = std::numeric_limits<double>::infinity();
  const PairShares infinite = compare_pairs({inf, inf, 20}, {inf, 15, 21}, MetricDirection::kHigherIsBetter);
  CHECK(infinite.tied == Approx(1.0 / 3.0));
  CHECK(infinite.a_better == Approx(1.0 / 3.0));
  CHECK_FALSE(std::isnan(infinite.test.p_value));
}

TEST_CASE("study stats: ordering share counts units where every step is at least as good") {
  // Three variants (worst first) on four units; higher is better.
  const std::vector<std::vector<double>> chain = {{1, 1, 3, 2}, {2, 1, 2, 2}, {3, 1, 4, 1}};
  CHECK(ordering_share(chain, MetricDirection::kHigherIsBetter) == Approx(0.5));  // units 0 and 1
  CHECK(ordering_share(chain, MetricDirection::kLowerIsBetter) == Approx(0.5));   // units 1 and 3 (ties count)
  CHECK(ordering_share({{}, {}}, MetricDirection::kHigherIsBetter) == 0.0);
  CHECK(at_least_as_good(2, 2, MetricDirection::kLowerIsBetter));
  CHECK_FALSE(at_least_as_good(std::nan(""), 2, MetricDirection::kHigherIsBetter));
}
