// fgmm-ceres never ends with a lower log-likelihood or a larger mean orthogonal residual than fgmm
// on the same data and parameters.
#include <catch2/catch.hpp>

#include <cmath>

#include <nlohmann/json.hpp>

#include "inklearn/core/errors.hpp"
#include "inklearn/core/loader.hpp"
#include "inklearn/core/rng.hpp"
#include "inklearn/test/plugins.hpp"

namespace {

using inklearn::FitResult;
using inklearn::MixtureModel;
using nlohmann::json;

const inklearn::PluginRegistry& registry() {
  static const auto reg = inklearn::test::registry_of({"fgmm", "fgmm-ceres"});
  return *reg;
}

FitResult fit(const std::string& id, const json& params, const Eigen::MatrixXd& X) {
  inklearn::RunContext ctx;
  ctx.seed = 9;
  return registry().create_as<MixtureModel>(id, params)->fit(X, ctx);
}

// Two noisy arcs with a few far outliers (where a robust axis fit can differ from least squares).
Eigen::MatrixXd arcs_with_outliers() {
  inklearn::Rng rng(5);
  Eigen::MatrixXd X(2100, 2);
  for (int i = 0; i < 2000; ++i) {
    const bool first = i < 1000;
    const double a = (first ? 0.3 : 3.6) + 1.6 * rng.uniform();
    const double r = (first ? 70.0 : 45.0) + 1.5 * rng.normal();
    X.row(i) << (first ? 100.0 : 190.0) + r * std::cos(a), 120.0 + r * std::sin(a);
  }
  for (int i = 2000; i < 2100; ++i) X.row(i) << 20.0 + 220.0 * rng.uniform(), 20.0 + 200.0 * rng.uniform();
  return X;
}

}  // namespace

TEST_CASE("fgmm-ceres is never worse than fgmm in log-likelihood or mean orthogonal residual") {
  const Eigen::MatrixXd X = arcs_with_outliers();
  int refined_total = 0;
  for (const json& params : {json{{"components", 2}}, json{{"components", 4}},
                             json{{"components", 4}, {"loss", "cauchy"}, {"loss_scale", 0.5}},
                             json{{"components", 3}, {"refine_max_kappa", 5.0}}}) {
    INFO(params.dump());
    json common = params;
    common.erase("loss");
    common.erase("loss_scale");
    common.erase("refine_max_kappa");
    const FitResult base = fit("fgmm", common, X);
    const FitResult refined = fit("fgmm-ceres", params, X);
    const double l0 = base.mixture.log_likelihood(X), l1 = refined.mixture.log_likelihood(X);
    CHECK(l1 >= l0);
    CHECK(refined.axes.l2.mean() <= base.axes.l2.mean());
    CHECK(refined.details["fgmm_log_likelihood"].get<double>() == Approx(l0).epsilon(1e-12));
    refined_total += refined.details["refined_components"].get<int>();
    CHECK(refined.axes.l1.size() == X.rows());
  }
  CHECK(refined_total > 0);  // the refinement does act, not only the guard
}
