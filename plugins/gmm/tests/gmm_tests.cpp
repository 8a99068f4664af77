// Tests of the gmm plugin, loaded as a real plugin library through inklearn::PluginRegistry.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <nlohmann/json.hpp>

#include "inklearn/core/errors.hpp"
#include "inklearn/core/loader.hpp"
#include "inklearn/core/mixture.hpp"
#include "inklearn/core/rng.hpp"
#include "inklearn/test/plugins.hpp"

namespace {

using inklearn::FitResult;
using inklearn::Mixture;
using inklearn::MixtureModel;
using nlohmann::json;

const inklearn::PluginRegistry& registry() {
  static const auto reg = inklearn::test::registry_of({"gmm"});
  return *reg;
}

std::shared_ptr<MixtureModel> gmm(const json& params) { return registry().create_as<MixtureModel>("gmm", params); }

FitResult fit(const json& params, const Eigen::MatrixXd& x, std::uint64_t run_seed = 1) {
  inklearn::RunContext ctx;
  ctx.seed = run_seed;
  return gmm(params)->fit(x, ctx);
}

Mixture make_mixture(const std::vector<double>& weights, const std::vector<Eigen::VectorXd>& means,
                     const std::vector<Eigen::MatrixXd>& covs) {
  std::vector<inklearn::Component> comps;
  for (std::size_t k = 0; k < weights.size(); ++k)
    comps.push_back(Mixture::linear_component(weights[k], means[k], covs[k]));
  return Mixture(static_cast<int>(means[0].size()), comps);
}

/// n samples drawn from `m` with a fixed seed.
Eigen::MatrixXd draw(const Mixture& m, int n, std::uint64_t seed) {
  inklearn::Rng rng(seed);
  const int d = m.dim();
  std::vector<Eigen::MatrixXd> chol;
  for (const auto& c : m.components()) chol.push_back(Eigen::LLT<Eigen::MatrixXd>(c.covariance).matrixL());
  Eigen::MatrixXd x(n, d);
  Eigen::VectorXd z(d);
  for (int i = 0; i < n; ++i) {
    double u = rng.uniform();
    int k = 0;
    while (k + 1 < m.size() && u >= m[k].weight) u -= m[k++].weight;
    for (int j = 0; j < d; ++j) z[j] = rng.normal();
    x.row(i) = (m[k].mean + chol[static_cast<std::size_t>(k)] * z).transpose();
  }
  return x;
}

Mixture three_component_truth() {
  Eigen::Matrix2d c0, c1, c2;
  c0 << 1.0, 0.3, 0.3, 0.5;
  c1 << 0.6, -0.2, -0.2, 0.8;
  c2 << 0.4, 0.0, 0.0, 1.5;
  return make_mixture({0.5, 0.3, 0.2}, {Eigen::Vector2d(0, 0), Eigen::Vector2d(6, 1), Eigen::Vector2d(2, 7)},
                      {c0, c1, c2});
}

/// Index of the component of `m` whose mean is nearest to `mean`.
int nearest_component(const Mixture& m, const Eigen::VectorXd& mean) {
  int best = 0;
  for (int k = 1; k < m.size(); ++k)
    if ((m[k].mean - mean).norm() < (m[best].mean - mean).norm()) best = k;
  return best;
}

/// A temporary file holding `j`, removed at the end of the test.
struct TempJson {
  explicit TempJson(const json& j, const std::string& name)
      : path(std::filesystem::temp_directory_path() / ("inklearn_gmm_test_" + name + ".json")) {
    std::ofstream(path) << j.dump();
  }
  ~TempJson() { std::filesystem::remove(path); }
  std::filesystem::path path;
};

// 3000 samples of four overlapping 2-D clusters: EM needs hundreds of passes and moves slowly.
Eigen::MatrixXd overlapping_clusters() {
  Eigen::Matrix2d c;
  c << 1.0, 0.4, 0.4, 1.0;
  const Mixture truth =
      make_mixture({0.25, 0.25, 0.25, 0.25},
                   {Eigen::Vector2d(0, 0), Eigen::Vector2d(1.5, 0), Eigen::Vector2d(0, 1.5), Eigen::Vector2d(1.5, 1.5)},
                   {c, c, c, c});
  return draw(truth, 3000, 3);
}

}  // namespace

TEST_CASE("the registry loads gmm as a mixture model with the shared parameter names", "[gmm]") {
  const auto& info = registry().get("gmm");
  REQUIRE(info.descriptor->kind == inklearn::PluginKind::kMixtureModel);
  REQUIRE(std::string(info.descriptor->version) == "1.1.0");
  std::vector<std::string> names;
  for (std::size_t i = 0; i < info.descriptor->n_params; ++i) names.push_back(info.descriptor->params[i].name);
  for (const char* shared : {"components", "max_iter", "tol", "seed", "reg_covar", "init", "init_mixture", "n_init"})
    REQUIRE(std::find(names.begin(), names.end(), shared) != names.end());
  REQUIRE_THROWS_AS(gmm({{"componets", 3}}), inklearn::ConfigError);
  REQUIRE_THROWS_AS(gmm({{"components_min", 5}, {"components_max", 3}}), inklearn::ConfigError);
}

TEST_CASE("EM recovers a known 3-component 2-D mixture from 20000 samples", "[gmm]") {
  const Mixture truth = three_component_truth();
  const Eigen::MatrixXd x = draw(truth, 20000, 11);
  const FitResult r = fit({{"components", 3}, {"seed", 5}}, x);
  REQUIRE(r.converged);
  REQUIRE(r.mixture.size() == 3);
  std::vector<int> used;
  for (int k = 0; k < 3; ++k) {
    const int j = nearest_component(r.mixture, truth[k].mean);
    used.push_back(j);
    const auto& est = r.mixture[j];
    const Eigen::ArrayXd sigma = truth[k].covariance.diagonal().array().sqrt();
    CHECK(((est.mean - truth[k].mean).array().abs() / sigma).maxCoeff() < 0.05);
    CHECK(std::abs(est.weight - truth[k].weight) < 0.02);
    CHECK((est.covariance - truth[k].covariance).norm() / truth[k].covariance.norm() < 0.05);
  }
  std::sort(used.begin(), used.end());
  REQUIRE(std::unique(used.begin(), used.end()) == used.end());
  // The reported log-likelihood is that of the returned mixture, as core computes it.
  const double loglik = r.details.at("log_likelihood").get<double>();
  CHECK(loglik == Approx(r.mixture.log_likelihood(x)).epsilon(1e-10));
  CHECK(r.log_likelihood_trace.back() == Approx(loglik).epsilon(1e-9));
}

TEST_CASE("the EM log-likelihood never decreases and tol = 0 runs exactly max_iter iterations", "[gmm]") {
  const Eigen::MatrixXd x = overlapping_clusters();
  const FitResult r = fit({{"components", 4}, {"tol", 0}, {"max_iter", 150}, {"seed", 2}}, x);
  REQUIRE(r.details.at("reseeded").get<int>() == 0);
  REQUIRE(r.iterations == 150);
  REQUIRE(r.log_likelihood_trace.size() == 150);
  REQUIRE_FALSE(r.converged);
  const double initial = r.details.at("initial_log_likelihood").get<double>();
  REQUIRE(r.log_likelihood_trace.front() >= initial - 1e-9 * std::abs(initial));
  for (std::size_t t = 1; t < r.log_likelihood_trace.size(); ++t) {
    const double before = r.log_likelihood_trace[t - 1];
    INFO("iteration " << t + 1);
    REQUIRE(r.log_likelihood_trace[t] >= before - 1e-9 * std::abs(before));
  }
  // Still moving after 150 iterations on this data, so the stop really came from max_iter.
  REQUIRE(r.log_likelihood_trace.back() > r.log_likelihood_trace.front());
}

TEST_CASE("accelerate = squarem reaches plain EM's fixed point in fewer passes and keeps max_iter", "[gmm]") {
  const Eigen::MatrixXd x = overlapping_clusters();
  const json common = {{"components", 4}, {"seed", 2}, {"tol", 1e-12}, {"max_iter", 100000}};
  json plain_params = common, fast_params = common;
  fast_params["accelerate"] = "squarem";
  const FitResult stopped = fit(plain_params, x);
  const FitResult fast = fit(fast_params, x);
  REQUIRE(stopped.converged);
  REQUIRE(fast.converged);
  INFO("plain EM " << stopped.iterations << " passes, SQUAREM " << fast.iterations);
  CHECK(fast.iterations * 3 < stopped.iterations);
  // The same fixed point; the reference is plain EM run for 30 000 passes.
  plain_params["tol"] = 0;
  plain_params["max_iter"] = 30000;
  const FitResult plain = fit(plain_params, x);
  // Plain EM's own stop at tol 1e-12 is ~1e-3 from it in the parameters (the likelihood is flat
  // along a ridge here); SQUAREM's stop must be at least as close, in L and in the parameters.
  const double lp = plain.details.at("log_likelihood").get<double>();
  const double lf = fast.details.at("log_likelihood").get<double>();
  const double ls = stopped.details.at("log_likelihood").get<double>();
  CHECK(lf == Approx(lp).epsilon(1e-9));
  CHECK(lf >= ls);
  CHECK(lf == Approx(fast.mixture.log_likelihood(x)).epsilon(1e-10));
  auto distance = [&](const Mixture& m) {
    double d = 0.0;
    for (int k = 0; k < 4; ++k) {
      const auto& a = plain.mixture[k];
      const auto& b = m[nearest_component(m, a.mean)];
      d = std::max({d, (a.mean - b.mean).norm(), (a.covariance - b.covariance).norm(), std::abs(a.weight - b.weight)});
    }
    return d;
  };
  INFO("parameter distance to the reference: plain stop " << distance(stopped.mixture) << ", SQUAREM stop "
                                                          << distance(fast.mixture));
  CHECK(distance(fast.mixture) <= distance(stopped.mixture));
  CHECK(distance(fast.mixture) < 1e-2);
  // Every pass counts against max_iter; tol = 0 spends exactly the budget.
  fast_params["tol"] = 0;
  fast_params["max_iter"] = 37;
  const FitResult capped = fit(fast_params, x);
  CHECK(capped.iterations == 37);
  CHECK(capped.log_likelihood_trace.size() == 37);
  CHECK_FALSE(capped.converged);
  // The result is the best mixture seen, and better than where 37 plain passes get.
  json plain_capped = plain_params;
  plain_capped["tol"] = 0;
  plain_capped["max_iter"] = 37;
  const double best = *std::max_element(capped.log_likelihood_trace.begin(), capped.log_likelihood_trace.end());
  CHECK(capped.details.at("log_likelihood").get<double>() == best);
  CHECK(best > fit(plain_capped, x).details.at("log_likelihood").get<double>());
  REQUIRE_THROWS_AS(gmm({{"accelerate", "aitken"}}), inklearn::ConfigError);
}

TEST_CASE("init = mixture starts from the file: max_iter 0 returns it, one iteration equals a reference EM step",
          "[gmm]") {
  const Mixture truth = three_component_truth();
  const Eigen::MatrixXd x = draw(truth, 2000, 21);
  Eigen::Matrix2d c0, c1, c2;
  c0 << 2.0, 0.1, 0.1, 1.0;
  c1 << 1.0, 0.0, 0.0, 1.0;
  c2 << 1.5, -0.3, -0.3, 2.0;
  const Mixture start = make_mixture(
      {0.4, 0.35, 0.25}, {Eigen::Vector2d(1, 1), Eigen::Vector2d(5, 0), Eigen::Vector2d(3, 6)}, {c0, c1, c2});
  const TempJson file(start.to_json(), "start");
  const json params = {{"init", "mixture"}, {"init_mixture", file.path.string()}, {"tol", 0}};

  SECTION("max_iter = 0 evaluates and returns the start unchanged") {
    json p = params;
    p["max_iter"] = 0;
    const FitResult r = fit(p, x);
    REQUIRE(r.iterations == 0);
    REQUIRE(r.log_likelihood_trace.empty());
    for (int k = 0; k < 3; ++k) {
      CHECK(r.mixture[k].weight == start[k].weight);
      CHECK(r.mixture[k].mean == start[k].mean);
      CHECK(r.mixture[k].covariance == start[k].covariance);
    }
    CHECK(r.details.at("initial_log_likelihood").get<double>() == Approx(start.log_likelihood(x)).epsilon(1e-12));
  }

  SECTION("one iteration equals the textbook M-step from core's responsibilities") {
    const double reg = 1e-3;
    json p = params;
    p["max_iter"] = 1;
    p["reg_covar"] = reg;
    const FitResult r = fit(p, x);
    REQUIRE(r.iterations == 1);
    const Eigen::MatrixXd resp = start.responsibilities(x);
    for (int k = 0; k < 3; ++k) {
      const double nk = resp.col(k).sum();
      const Eigen::VectorXd mean = (x.transpose() * resp.col(k)) / nk;
      const Eigen::MatrixXd centred = x.rowwise() - mean.transpose();
      Eigen::MatrixXd cov = (centred.array().colwise() * resp.col(k).array()).matrix().transpose() * centred / nk;
      cov.diagonal().array() += reg;
      CHECK(r.mixture[k].weight == Approx(nk / x.rows()).epsilon(1e-12));
      CHECK((r.mixture[k].mean - mean).norm() < 1e-10 * mean.norm());
      CHECK((r.mixture[k].covariance - cov).norm() < 1e-10 * cov.norm());
    }
    CHECK(r.log_likelihood_trace.at(0) == Approx(r.mixture.log_likelihood(x)).epsilon(1e-12));
  }

  SECTION("mismatched or missing starts are clear errors") {
    json p = params;
    p["components"] = 4;
    REQUIRE_THROWS_WITH(gmm(p), Catch::Contains("has 3 components"));
    REQUIRE_THROWS_WITH(gmm({{"init", "mixture"}, {"init_mixture", "/nonexistent/start.json"}}),
                        Catch::Contains("/nonexistent/start.json"));
    REQUIRE_THROWS_WITH(gmm({{"init", "mixture"}}), Catch::Contains("init_mixture names no file"));
    REQUIRE_THROWS_WITH(gmm({{"init_mixture", file.path.string()}}), Catch::Contains("use init = \"mixture\""));
    const Eigen::MatrixXd x3 = Eigen::MatrixXd::Random(50, 3);
    REQUIRE_THROWS_AS(fit(params, x3), inklearn::DataError);
  }
}

TEST_CASE("fits are deterministic for a seed and seed 0 takes the run seed", "[gmm]") {
  const Eigen::MatrixXd x = draw(three_component_truth(), 3000, 4);
  const FitResult a = fit({{"components", 3}, {"seed", 9}, {"init", "random"}}, x, 100);
  const FitResult b = fit({{"components", 3}, {"seed", 9}, {"init", "random"}}, x, 200);
  REQUIRE(a.mixture.to_json() == b.mixture.to_json());
  REQUIRE(a.log_likelihood_trace == b.log_likelihood_trace);
  const FitResult c = fit({{"components", 3}, {"init", "random"}}, x, 9);
  REQUIRE(c.mixture.to_json() == a.mixture.to_json());
  // Another seed draws other seeds: compare the raw seeded partitions (no Lloyd, one restart).
  json seeds_only = {{"components", 3}, {"init", "random"}, {"n_init", 1}, {"kmeans_iter", 0}, {"max_iter", 0}};
  seeds_only["seed"] = 9;
  const FitResult nine = fit(seeds_only, x);
  seeds_only["seed"] = 10;
  const FitResult ten = fit(seeds_only, x);
  REQUIRE(nine.details.at("kmeans_sse") != ten.details.at("kmeans_sse"));
}

TEST_CASE("more k-means restarts never give a worse initial partition", "[gmm]") {
  const Eigen::MatrixXd x = draw(three_component_truth(), 3000, 8);
  const FitResult one = fit({{"components", 6}, {"seed", 3}, {"n_init", 1}, {"max_iter", 0}}, x);
  const FitResult five = fit({{"components", 6}, {"seed", 3}, {"n_init", 5}, {"max_iter", 0}}, x);
  REQUIRE(five.details.at("kmeans_sse").get<double>() <= one.details.at("kmeans_sse").get<double>());
}

TEST_CASE("components = auto picks the true K on well-separated data by BIC", "[gmm]") {
  const Eigen::Matrix2d c = Eigen::Matrix2d::Identity() * 0.5;
  const Mixture truth = make_mixture(
      {0.3, 0.2, 0.25, 0.25},
      {Eigen::Vector2d(0, 0), Eigen::Vector2d(10, 0), Eigen::Vector2d(0, 10), Eigen::Vector2d(10, 10)}, {c, c, c, c});
  const Eigen::MatrixXd x = draw(truth, 2000, 6);
  const FitResult r = fit({{"components", "auto"}, {"components_min", 1}, {"components_max", 7}, {"seed", 1}}, x);
  REQUIRE(r.details.at("k").get<int>() == 4);
  REQUIRE(r.mixture.size() == 4);
  const json& candidates = r.details.at("k_candidates");
  REQUIRE(candidates.size() == 7);
  for (const auto& cand : candidates) CHECK(cand.at("bic").get<double>() >= r.details.at("bic").get<double>());
  // The chosen candidate is exactly the fixed-K fit with the same seed.
  const FitResult fixed = fit({{"components", 4}, {"seed", 1}}, x);
  REQUIRE(fixed.mixture.to_json() == r.mixture.to_json());
}

TEST_CASE("fewer samples than components is a DataError that says so", "[gmm]") {
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(5, 2);
  REQUIRE_THROWS_AS(fit({{"components", 8}}, x), inklearn::DataError);
  REQUIRE_THROWS_WITH(fit({{"components", 8}}, x), Catch::Contains("5 samples cannot be fitted with 8 components"));
  REQUIRE_THROWS_WITH(fit({{"components", "auto"}, {"components_min", 6}}, x), Catch::Contains("only 5 samples"));
}

TEST_CASE("degenerate data: identical, single and collinear points stay finite or fail clearly", "[gmm]") {
  SECTION("identical points: every component sits on the point with covariance reg_covar I") {
    const Eigen::RowVector3d point(1.0, -2.0, 3.0);
    const Eigen::MatrixXd x = point.replicate(50, 1);
    const FitResult r = fit({{"components", 3}, {"reg_covar", 1e-4}}, x);
    REQUIRE(r.details.at("reseeded").get<int>() >= 2);
    for (const auto& c : r.mixture.components()) {
      CHECK((c.mean.transpose() - point).norm() < 1e-12);
      CHECK((c.covariance - 1e-4 * Eigen::Matrix3d::Identity()).norm() < 1e-12);
    }
    REQUIRE(std::isfinite(r.details.at("log_likelihood").get<double>()));
  }
  SECTION("identical points with reg_covar = 0 ask for reg_covar > 0") {
    const Eigen::MatrixXd x = Eigen::RowVector2d(4.0, 4.0).replicate(20, 1);
    REQUIRE_THROWS_AS(fit({{"components", 2}, {"reg_covar", 0}}, x), inklearn::DataError);
    REQUIRE_THROWS_WITH(fit({{"components", 1}, {"reg_covar", 0}}, x), Catch::Contains("set reg_covar > 0"));
  }
  SECTION("a single point fits one component") {
    const Eigen::MatrixXd x = Eigen::RowVector2d(0.5, 7.0);
    const FitResult r = fit({{"components", "auto"}}, x);
    REQUIRE(r.mixture.size() == 1);
    CHECK(r.mixture[0].mean == Eigen::Vector2d(0.5, 7.0));
    CHECK((r.mixture[0].covariance - 1e-6 * Eigen::Matrix2d::Identity()).norm() < 1e-15);
  }
  SECTION("collinear points: the variance across the line is reg_covar") {
    Eigen::MatrixXd x(400, 2);
    for (int i = 0; i < 400; ++i) {
      const double t = (i < 200 ? 0.0 : 20.0) + 0.01 * (i % 200);
      x.row(i) << t, 2.0 * t + 1.0;
    }
    const FitResult r = fit({{"components", 2}, {"seed", 4}}, x);
    for (const auto& c : r.mixture.components()) {
      const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(c.covariance);
      CHECK(es.eigenvalues()[0] == Approx(1e-6).epsilon(1e-3));
      CHECK(es.eigenvalues()[1] > 0.1);
    }
    REQUIRE_THROWS_WITH(fit({{"components", 2}, {"reg_covar", 0}}, x), Catch::Contains("collinear"));
  }
}

TEST_CASE("one-dimensional data work like any other D", "[gmm]") {
  Eigen::MatrixXd c0(1, 1), c1(1, 1);
  c0 << 1.0;
  c1 << 0.25;
  Eigen::VectorXd m0(1), m1(1);
  m0 << -3.0;
  m1 << 4.0;
  const Mixture truth = make_mixture({0.6, 0.4}, {m0, m1}, {c0, c1});
  const FitResult r = fit({{"components", 2}}, draw(truth, 5000, 2));
  for (int k = 0; k < 2; ++k) {
    const int j = nearest_component(r.mixture, truth[k].mean);
    CHECK(std::abs(r.mixture[j].mean[0] - truth[k].mean[0]) < 0.05 * std::sqrt(truth[k].covariance(0, 0)));
    CHECK(std::abs(r.mixture[j].weight - truth[k].weight) < 0.02);
  }
}
