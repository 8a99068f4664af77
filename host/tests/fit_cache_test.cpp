// FitCache: a fit is reused only for the same plugin, parameters, seed and samples.
#include <catch2/catch.hpp>

#include <cmath>
#include <stdexcept>

#include "inklearn/host/fit_cache.hpp"

using inklearn::FitResult;
using inklearn::host::FitCache;

namespace {

// A "fit" that records that it ran and whose result names the call.
struct CountingFit {
  int calls = 0;
  FitResult operator()() {
    FitResult r;
    r.iterations = ++calls;
    return r;
  }
};

}  // namespace

TEST_CASE("FitCache reuses a fit only when plugin, parameters, seed and samples are identical", "[fit_cache]") {
  FitCache cache;
  CountingFit fit;
  Eigen::MatrixXd x(3, 2);
  x << 0, 1, 2, 3, 4, 5;
  const nlohmann::json params = {{"components", 2}, {"tol", 1e-6}};
  const auto get = [&](const std::string& id, const nlohmann::json& p, std::uint64_t seed, const Eigen::MatrixXd& s) {
    return cache.get(id, p, seed, s, [&] { return fit(); }).iterations;
  };

  CHECK(get("gmm", params, 1, x) == 1);
  CHECK(get("gmm", params, 1, x) == 1);  // reused
  CHECK(cache.reused() == 1);
  CHECK(fit.calls == 1);

  CHECK(get("fgmm", params, 1, x) == 2);                             // another plugin
  CHECK(get("gmm", {{"components", 3}, {"tol", 1e-6}}, 1, x) == 3);  // other parameters
  CHECK(get("gmm", params, 2, x) == 4);                              // another seed
  Eigen::MatrixXd y = x;
  y(2, 1) = std::nextafter(5.0, 6.0);
  CHECK(get("gmm", params, 1, y) == 5);             // samples differing in one bit
  CHECK(get("gmm", params, 1, x.topRows(2)) == 6);  // fewer samples
  CHECK(fit.calls == 6);
  CHECK(cache.reused() == 1);

  // Parameter order does not matter (canonical JSON), and every cached entry stays reachable.
  CHECK(get("gmm", {{"tol", 1e-6}, {"components", 2}}, 1, x) == 1);
  CHECK(get("gmm", params, 1, y) == 5);
  CHECK(cache.reused() == 3);
}

TEST_CASE("FitCache caches nothing when the fit throws", "[fit_cache]") {
  FitCache cache;
  const Eigen::MatrixXd x = Eigen::MatrixXd::Zero(4, 2);
  CHECK_THROWS_AS(cache.get("gmm", {}, 1, x, []() -> FitResult { throw std::runtime_error("no"); }),
                  std::runtime_error);
  CHECK(cache
            .get("gmm", {}, 1, x,
                 [] {
                   FitResult r;
                   r.iterations = 7;
                   return r;
                 })
            .iterations == 7);
  CHECK(cache.reused() == 0);
}

TEST_CASE("FitCache reuses a regression only for the same key, samples and median", "[fit_cache]") {
  FitCache cache;
  int calls = 0;
  const auto compute = [&] {
    inklearn::host::StrokeRegression g;
    g.regression.time = Eigen::VectorXd::Constant(1, ++calls);
    return g;
  };
  Eigen::MatrixXd x(3, 2), m(2, 2);
  x << 0, 1, 2, 3, 4, 5;
  m << 0, 0, 4, 5;
  const auto get = [&](const std::string& key, const Eigen::MatrixXd& s, const Eigen::MatrixXd& med) {
    return cache.regression(key, s, med, compute).regression.time[0];
  };
  CHECK(get("gmm 1 gmr", x, m) == 1);
  CHECK(get("gmm 1 gmr", x, m) == 1);
  CHECK(cache.reused_regressions() == 1);
  CHECK(get("gmm 1 fgmr", x, m) == 2);  // other settings
  Eigen::MatrixXd m2 = m;
  m2(1, 0) = std::nextafter(4.0, 5.0);
  CHECK(get("gmm 1 gmr", x, m2) == 3);  // another median
  CHECK(get("gmm 1 gmr", x.topRows(2), m) == 4);  // other samples
  CHECK(calls == 4);
  CHECK(cache.reused() == 0);  // fits and regressions are counted apart
  CHECK_THROWS_AS(cache.regression("thrown", x, m,
                                   []() -> inklearn::host::StrokeRegression { throw std::runtime_error("no"); }),
                  std::runtime_error);
  CHECK(get("thrown", x, m) == 5);  // nothing was cached for the throw
  CHECK(cache.reused_regressions() == 1);
}
