// Tests of the gmm plugin's kernels (src/kernels.cpp, compiled into this test as into the plugin)
// against direct computations: Eigen's Cholesky for the densities, std::exp and std::log for the
// log-sum-exp, plain loops for the statistics and the nearest centres.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "inklearn/core/rng.hpp"
#include "kernels.hpp"

namespace {

using inklearn::gmm_plugin::accumulate_block;
using inklearn::gmm_plugin::Block;
using inklearn::gmm_plugin::ComponentFactor;
using inklearn::gmm_plugin::estep_block;
using inklearn::gmm_plugin::kBlock;
using inklearn::gmm_plugin::nearest_centres;
using inklearn::gmm_plugin::squared_distances;

constexpr double kLog2Pi = 1.8378770664093454836;

/// A component as the kernels see it, built from a weight, mean and covariance.
struct Component {
  Eigen::VectorXd mean, inv_diag;
  Eigen::MatrixXd chol, sub;
  double log_norm = 0.0;

  Component(double weight, const Eigen::VectorXd& mu, const Eigen::MatrixXd& cov) : mean(mu) {
    chol = Eigen::LLT<Eigen::MatrixXd>(cov).matrixL();
    const Eigen::Index d = mu.size();
    inv_diag = chol.diagonal().cwiseInverse();
    sub = Eigen::MatrixXd::Zero(d, d);
    for (Eigen::Index j = 0; j < d; ++j)
      for (Eigen::Index i = 0; i < j; ++i) sub(j, i) = chol(j, i) * inv_diag[j];
    const double log_w = weight > 0.0 ? std::log(weight) : -std::numeric_limits<double>::infinity();
    log_norm = log_w - 0.5 * (static_cast<double>(d) * kLog2Pi + 2.0 * chol.diagonal().array().log().sum());
  }
  ComponentFactor view() const { return {mean.data(), inv_diag.data(), sub.data(), log_norm}; }
  /// log w N(x; mu, Sigma), directly.
  double log_density(const Eigen::VectorXd& x) const {
    const Eigen::VectorXd y = chol.triangularView<Eigen::Lower>().solve(x - mean);
    return log_norm - 0.5 * y.squaredNorm();
  }
};

/// The kernels' buffers for K components in D dimensions.
struct Buffers {
  std::vector<double> y, lp, top, sum;
  std::vector<ComponentFactor> views;
  Buffers(int d, const std::vector<Component>& comps)
      : y(static_cast<std::size_t>(kBlock * d) * comps.size()),
        lp(static_cast<std::size_t>(kBlock) * comps.size()),
        top(kBlock),
        sum(kBlock) {
    for (const Component& c : comps) views.push_back(c.view());
  }
  Block block(const Eigen::MatrixXd& x, Eigen::Index start, Eigen::Index len) {
    return {x.data() + start, x.outerStride(), len, static_cast<int>(x.cols()), static_cast<int>(views.size()),
            views.data(), y.data(), lp.data(), top.data(), sum.data()};
  }
};

Eigen::MatrixXd random_samples(Eigen::Index n, Eigen::Index d, std::uint64_t seed, double spread) {
  inklearn::Rng rng(seed);
  Eigen::MatrixXd x(n, d);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < d; ++j) x(i, j) = spread * (2.0 * rng.uniform() - 1.0);
  return x;
}

std::vector<Component> random_components(int k, Eigen::Index d, std::uint64_t seed) {
  inklearn::Rng rng(seed);
  std::vector<Component> comps;
  for (int c = 0; c < k; ++c) {
    Eigen::MatrixXd a(d, d);
    for (Eigen::Index i = 0; i < d; ++i)
      for (Eigen::Index j = 0; j < d; ++j) a(i, j) = 2.0 * rng.uniform() - 1.0;
    Eigen::VectorXd mu(d);
    for (Eigen::Index j = 0; j < d; ++j) mu[j] = 8.0 * (2.0 * rng.uniform() - 1.0);
    const Eigen::MatrixXd cov = a * a.transpose() + 0.2 * Eigen::MatrixXd::Identity(d, d);
    comps.emplace_back(0.1 + rng.uniform(), mu, cov);
  }
  return comps;
}

}  // namespace

TEST_CASE("estep_block: log-likelihood and responsibilities equal a direct log-sum-exp", "[gmm][kernels]") {
  for (const Eigen::Index d : {1, 2, 3, 5}) {
    const int k = 7;
    const Eigen::Index n = 300;  // one full block and a partial one
    const Eigen::MatrixXd x = random_samples(n, d, 11 + d, 10.0);
    const std::vector<Component> comps = random_components(k, d, 29 + d);
    Buffers buf(static_cast<int>(d), comps);
    double total = 0.0, reference_total = 0.0;
    std::vector<double> per_sample(static_cast<std::size_t>(n));
    for (Eigen::Index start = 0; start < n; start += kBlock) {
      const Eigen::Index len = std::min<Eigen::Index>(kBlock, n - start);
      Block b = buf.block(x, start, len);
      total += estep_block(b, nullptr);
      for (Eigen::Index s = 0; s < len; ++s) {
        const Eigen::VectorXd xs = x.row(start + s).transpose();
        std::vector<double> lp;
        double top = -std::numeric_limits<double>::infinity();
        for (const Component& c : comps) top = std::max(top, lp.emplace_back(c.log_density(xs)));
        double sum = 0.0;
        for (double v : lp) sum += std::exp(v - top);
        const double log_p = top + std::log(sum);
        reference_total += log_p;
        for (int c = 0; c < k; ++c) {
          // lp and log p each carry a rounding error of a few ulp of their size (the whitening
          // and |y|^2 round differently here), which is an absolute error of the exponent and so a
          // relative error of r: the tolerance grows with their magnitudes.
          const double lpc = lp[static_cast<std::size_t>(c)];
          const double r = std::exp(lpc - log_p);
          CHECK(buf.lp[static_cast<std::size_t>(c * kBlock + s)] ==
                Approx(r).epsilon(1e-14 + 4e-15 * (std::abs(lpc) + std::abs(log_p))).margin(1e-300));
        }
      }
      // The per-sample path gives the same values one log at a time.
      b = buf.block(x, start, len);
      estep_block(b, per_sample.data() + start);
    }
    CHECK(total == Approx(reference_total).epsilon(1e-14));
    double per_sample_total = 0.0;
    for (double v : per_sample) per_sample_total += v;
    CHECK(per_sample_total == Approx(reference_total).epsilon(1e-14));
  }
}

TEST_CASE("estep_block: an empty component gets nothing, a far one underflows to exactly 0", "[gmm][kernels]") {
  const Eigen::MatrixXd x = (Eigen::MatrixXd(3, 2) << 0.0, 0.0, 0.5, -0.5, 1e3, 1e3).finished();
  std::vector<Component> comps;
  comps.emplace_back(0.5, Eigen::Vector2d(0.0, 0.0), Eigen::Matrix2d::Identity());
  comps.emplace_back(0.0, Eigen::Vector2d(0.0, 0.0), Eigen::Matrix2d::Identity());  // weight 0: log w = -inf
  comps.emplace_back(0.5, Eigen::Vector2d(1e3, 1e3), Eigen::Matrix2d::Identity());
  Buffers buf(2, comps);
  Block b = buf.block(x, 0, 3);
  const double total = estep_block(b, nullptr);
  for (int s = 0; s < 3; ++s) CHECK(buf.lp[static_cast<std::size_t>(kBlock + s)] == 0.0);
  // Samples 0 and 1 are ~1e6 squared units from component 2 (exponent far below -708).
  CHECK(buf.lp[0] == 1.0);
  CHECK(buf.lp[1] == 1.0);
  CHECK(buf.lp[2 * kBlock + 0] == 0.0);
  CHECK(buf.lp[2 * kBlock + 2] == 1.0);
  const double expected = 3 * (std::log(0.5) - std::log(2.0 * M_PI)) - 0.5 * (0.0 + 0.5 + 0.0);
  CHECK(total == Approx(expected).epsilon(1e-15));
}

TEST_CASE("accumulate_block: counts and whitened first and second moments", "[gmm][kernels]") {
  const Eigen::Index d = 3, n = 200;
  const int k = 4;
  const Eigen::MatrixXd x = random_samples(n, d, 5, 6.0);
  const std::vector<Component> comps = random_components(k, d, 9);
  Buffers buf(static_cast<int>(d), comps);
  Block b = buf.block(x, 0, n);
  estep_block(b, nullptr);
  std::vector<double> count(k, 0.0), first(d * k, 0.0), second(d * d * k, 0.0);
  accumulate_block(b, count.data(), first.data(), second.data());
  for (int c = 0; c < k; ++c) {
    double nk = 0.0;
    Eigen::VectorXd s1 = Eigen::VectorXd::Zero(d);
    Eigen::MatrixXd s2 = Eigen::MatrixXd::Zero(d, d);
    for (Eigen::Index s = 0; s < n; ++s) {
      const double r = buf.lp[static_cast<std::size_t>(c * kBlock + s)];
      const Eigen::VectorXd y =
          comps[static_cast<std::size_t>(c)].chol.triangularView<Eigen::Lower>().solve(
              x.row(s).transpose() - comps[static_cast<std::size_t>(c)].mean);
      nk += r;
      s1 += r * y;
      s2 += r * y * y.transpose();
    }
    CHECK(count[static_cast<std::size_t>(c)] == Approx(nk).epsilon(1e-13));
    for (Eigen::Index i = 0; i < d; ++i) {
      CHECK(first[static_cast<std::size_t>(i + c * d)] == Approx(s1[i]).epsilon(1e-12).margin(1e-12));
      for (Eigen::Index j = i; j < d; ++j)
        CHECK(second[static_cast<std::size_t>(i + j * d + c * d * d)] == Approx(s2(i, j)).epsilon(1e-12).margin(1e-12));
    }
  }
}

TEST_CASE("nearest_centres and squared_distances: brute force, ties to the lowest index", "[gmm][kernels]") {
  const Eigen::Index d = 3, n = 257;
  const int k = 6;
  Eigen::MatrixXd x = random_samples(n, d, 3, 4.0);
  Eigen::MatrixXd centres = random_samples(k, d, 4, 4.0).transpose();  // D x K
  centres.col(4) = centres.col(1);  // a tie: the lowest index wins
  x.row(7) = centres.col(1).transpose();
  std::vector<double> dist(static_cast<std::size_t>(n)), nearest(static_cast<std::size_t>(n)),
      which(static_cast<std::size_t>(n)), to_first(static_cast<std::size_t>(n));
  nearest_centres(x.data(), x.outerStride(), n, static_cast<int>(d), centres.data(), k, dist.data(), nearest.data(),
                  which.data());
  squared_distances(x.data(), x.outerStride(), n, static_cast<int>(d), centres.data(), to_first.data());
  for (Eigen::Index s = 0; s < n; ++s) {
    double best = std::numeric_limits<double>::infinity();
    int arg = -1;
    for (int c = 0; c < k; ++c) {
      double d2 = 0.0;
      for (Eigen::Index j = 0; j < d; ++j) d2 += (x(s, j) - centres(j, c)) * (x(s, j) - centres(j, c));
      if (c == 0) CHECK(to_first[static_cast<std::size_t>(s)] == d2);
      if (d2 < best) best = d2, arg = c;
    }
    CHECK(nearest[static_cast<std::size_t>(s)] == best);
    CHECK(which[static_cast<std::size_t>(s)] == static_cast<double>(arg));
  }
  CHECK(which[7] == 1.0);
  CHECK(nearest[7] == 0.0);
}
