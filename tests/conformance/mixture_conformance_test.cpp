// Conformance of every discovered mixture-model plugin to the interface contract of
// kinds/mixture_model.hpp: determinism for a seed, a valid mixture (weights sum to 1, finite
// parameters), L1/L2 for every sample, clear errors on bad input, and a clear error or a
// well-defined result on degenerate data (never NaN, never a hang: max_iter is bounded).
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "inklearn/core/errors.hpp"
#include "inklearn/core/loader.hpp"
#include "inklearn/core/rng.hpp"
#include "conformance.hpp"

namespace {

using inklearn::FitResult;
using inklearn::MixtureModel;
using nlohmann::json;

using inklearn::conformance::registry;

std::vector<std::string> mixture_plugins() { return inklearn::conformance::plugins_of(inklearn::PluginKind::kMixtureModel); }

FitResult fit(const std::string& id, int k, const Eigen::MatrixXd& X, std::uint64_t seed = 7) {
  inklearn::RunContext ctx;
  ctx.seed = seed;
  return registry().create_as<MixtureModel>(id, {{"components", k}, {"max_iter", 100}})->fit(X, ctx);
}

// Two noisy curved strokes in a 256 x 256 frame.
Eigen::MatrixXd strokes() {
  inklearn::Rng rng(11);
  Eigen::MatrixXd X(600, 2);
  for (int i = 0; i < 600; ++i) {
    const double t = rng.uniform();
    if (i % 2 == 0)
      X.row(i) << 40 + 150 * t + rng.normal(), 60 + 40 * t * t + rng.normal();
    else
      X.row(i) << 120 + 30 * std::sin(3 * t) + rng.normal(), 80 + 120 * t + rng.normal();
  }
  return X;
}

void check_valid(const FitResult& r, const Eigen::MatrixXd& X) {
  const inklearn::Mixture& m = r.mixture;
  REQUIRE(m.size() >= 1);
  CHECK(m.dim() == X.cols());
  double total = 0.0;
  for (const auto& c : m.components()) {
    total += c.weight;
    CHECK(std::isfinite(c.weight));
    CHECK(c.mean.allFinite());
    CHECK(c.covariance.allFinite());
    CHECK(c.translation.allFinite());
    CHECK(c.rotation.allFinite());
    CHECK(std::isfinite(c.curvature));
    CHECK(std::isfinite(c.offset));
    CHECK(c.sigma1 > 0.0);
    CHECK(c.sigma2 > 0.0);
  }
  CHECK(total == Approx(1.0).epsilon(1e-9));
  CHECK_NOTHROW(m.validate());
  REQUIRE(r.axes.component.size() == X.rows());
  REQUIRE(r.axes.l1.size() == X.rows());
  REQUIRE(r.axes.l2.size() == X.rows());
  CHECK(r.axes.l1.allFinite());
  CHECK(r.axes.l2.allFinite());
  CHECK(r.axes.l2.minCoeff() >= 0.0);
  CHECK(r.axes.component.minCoeff() >= 0);
  CHECK(r.axes.component.maxCoeff() < m.size());
  CHECK(std::isfinite(m.log_likelihood(X)));
  for (const double l : r.log_likelihood_trace) CHECK(std::isfinite(l));
}

// Degenerate data: an inklearn::Error with a message, or a valid result.
void check_error_or_valid(const std::string& id, int k, const Eigen::MatrixXd& X) {
  try {
    check_valid(fit(id, k, X), X);
  } catch (const inklearn::Error& e) {
    CHECK(std::string(e.what()).size() > 10);
  }
}

}  // namespace

TEST_CASE("at least the in-tree mixture plugins are discovered") {
  const auto ids = mixture_plugins();
  INFO("rejected files: " << registry().rejected().size());
  CHECK(ids.size() >= 1);
}

TEST_CASE("every mixture plugin: valid mixture and L1/L2 for every sample") {
  const Eigen::MatrixXd X = strokes();
  for (const auto& id : mixture_plugins()) {
    INFO(id);
    check_valid(fit(id, 3, X), X);
  }
}

TEST_CASE("every mixture plugin: deterministic for a seed") {
  const Eigen::MatrixXd X = strokes();
  for (const auto& id : mixture_plugins()) {
    INFO(id);
    const FitResult a = fit(id, 3, X, 21), b = fit(id, 3, X, 21);
    CHECK(a.mixture.to_json() == b.mixture.to_json());
    CHECK(a.log_likelihood_trace == b.log_likelihood_trace);
    CHECK(a.axes.l1 == b.axes.l1);
  }
}

TEST_CASE("every mixture plugin: DataError for empty and NaN input") {
  Eigen::MatrixXd nan = strokes();
  nan(17, 1) = std::nan("");
  for (const auto& id : mixture_plugins()) {
    INFO(id);
    CHECK_THROWS_AS(fit(id, 2, Eigen::MatrixXd(0, 2)), inklearn::DataError);
    CHECK_THROWS_AS(fit(id, 2, nan), inklearn::DataError);
  }
}

TEST_CASE("every mixture plugin: degenerate data gives a clear error or a well-defined result") {
  Eigen::MatrixXd collinear(200, 2), duplicates(60, 2);
  for (int i = 0; i < 200; ++i) collinear.row(i) << 10 + 0.5 * i, 20 + 0.25 * i;
  for (int i = 0; i < 60; ++i) duplicates.row(i) << 42, 17;
  const Eigen::MatrixXd single = (Eigen::MatrixXd(1, 2) << 5, 9).finished();
  const Eigen::MatrixXd three = (Eigen::MatrixXd(3, 2) << 0, 0, 1, 0, 0, 1).finished();
  for (const auto& id : mixture_plugins()) {
    INFO(id);
    {
      INFO("collinear");
      check_error_or_valid(id, 2, collinear);
    }
    {
      INFO("K > N");
      check_error_or_valid(id, 5, three);
    }
    {
      INFO("duplicates");
      check_error_or_valid(id, 3, duplicates);
    }
    {
      INFO("single pixel");
      check_error_or_valid(id, 1, single);
    }
  }
}
