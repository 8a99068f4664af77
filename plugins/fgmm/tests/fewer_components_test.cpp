// On curved data FGMM reaches GMM's log-likelihood with fewer components (method.md §2; issue 3):
// an arc, a quarter circle and an S curve, where the smallest K at which fgmm reaches gmm's
// log-likelihood at a reference K is compared. On 水 (thick strokes, 8750 pixels) the gain of a
// curved axis is of the order of the spread between k-means++ local optima, so only the same-K
// comparison over the best of two seeds is asserted; the K chosen by "auto" is measured by
// bench/mixtures (mixture_bench auto).
#include <catch2/catch.hpp>

#include <cmath>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "inklearn/core/errors.hpp"
#include "inklearn/core/loader.hpp"
#include "inklearn/core/rng.hpp"
#include "inklearn/test/plugins.hpp"

namespace {

using inklearn::FitResult;
using inklearn::MixtureModel;
using nlohmann::json;
constexpr double kPi = 3.14159265358979323846;

const inklearn::PluginRegistry& registry() {
  static const auto reg = inklearn::test::registry_of({"fgmm", "gmm"});
  return *reg;
}

double log_likelihood(const std::string& id, int k, const Eigen::MatrixXd& X, std::uint64_t seed = 2) {
  inklearn::RunContext ctx;
  ctx.seed = seed;
  const FitResult r = registry().create_as<MixtureModel>(id, {{"components", k}})->fit(X, ctx);
  return r.mixture.log_likelihood(X);
}

// Smallest K in 1..k_max whose log-likelihood reaches `target` (k_max + 1 if none).
int components_to_reach(const std::string& id, double target, int k_max, const Eigen::MatrixXd& X) {
  for (int k = 1; k <= k_max; ++k)
    if (log_likelihood(id, k, X) >= target) return k;
  return k_max + 1;
}

// Arc of a circle (centre (128, 128), radius r, angles a0..a1) with normal noise of 1.5 px.
Eigen::MatrixXd arc(double r, double a0, double a1, int n, std::uint64_t seed) {
  inklearn::Rng rng(seed);
  Eigen::MatrixXd X(n, 2);
  for (int i = 0; i < n; ++i) {
    const double a = a0 + (a1 - a0) * rng.uniform(), rr = r + 1.5 * rng.normal();
    X.row(i) << 128.0 + rr * std::cos(a), 128.0 + rr * std::sin(a);
  }
  return X;
}

Eigen::MatrixXd s_curve(int n, std::uint64_t seed) {
  Eigen::MatrixXd X(n, 2);
  X << arc(50, kPi, 2.2 * kPi, n / 2, seed), arc(50, 0.0, 1.2 * kPi, n - n / 2, seed + 1);
  X.bottomRows(n - n / 2).col(0).array() += 100.0;  // the second arc continues the first
  return X;
}

Eigen::MatrixXd water() {
  const cv::Mat im = cv::imread(std::string(INKLEARN_SOURCE_DIR) + "/tests/data/hanzi/6c34.png", cv::IMREAD_GRAYSCALE);
  REQUIRE_FALSE(im.empty());
  std::vector<Eigen::Vector2d> pts;
  for (int r = 0; r < im.rows; ++r)
    for (int c = 0; c < im.cols; ++c)
      if (im.at<std::uint8_t>(r, c) < 128) pts.emplace_back(c, r);
  Eigen::MatrixXd X(static_cast<Eigen::Index>(pts.size()), 2);
  for (std::size_t i = 0; i < pts.size(); ++i) X.row(static_cast<Eigen::Index>(i)) = pts[i].transpose();
  return X;
}

void check_fewer(const Eigen::MatrixXd& X, int k_ref) {
  const double target = log_likelihood("gmm", k_ref, X);
  const int k_fgmm = components_to_reach("fgmm", target, k_ref, X);
  INFO("gmm at K = " << k_ref << ": logL " << target << "; fgmm reaches it with K = " << k_fgmm);
  CHECK(k_fgmm < k_ref);
}

}  // namespace

TEST_CASE("an arc: fgmm reaches gmm's log-likelihood with fewer components") {
  check_fewer(arc(70, 0.2, 2.4, 2000, 1), 3);
}

TEST_CASE("a quarter circle: fgmm reaches gmm's log-likelihood with fewer components") {
  check_fewer(arc(90, 0.0, kPi / 2, 2000, 3), 3);
}

TEST_CASE("an S curve: fgmm reaches gmm's log-likelihood with fewer components") { check_fewer(s_curve(3000, 5), 4); }

TEST_CASE("水: with the same K, fgmm's best of two seeds fits at least as well as gmm's") {
  const Eigen::MatrixXd X = water();
  for (const int k : {10, 12}) {
    const double g = std::max(log_likelihood("gmm", k, X, 1), log_likelihood("gmm", k, X, 2));
    const double f = std::max(log_likelihood("fgmm", k, X, 1), log_likelihood("fgmm", k, X, 2));
    INFO("K = " << k << ": gmm logL " << g << ", fgmm logL " << f);
    CHECK(f >= g);
  }
}
