// Benchmark of the "gmr" plugin (issue 2): a K = 8 mixture on (t, x, y), conditioned on t, 1000
// queries, mean and covariance per query. Prints one JSON line per measurement (bench_util.hpp),
// then the peers' anchor figures as separate lines: pbdlib and gmr cannot be installed here, so
// their figures were measured elsewhere on this kind of machine and are NOT same-run measurements.
//
// Usage: bench_gmr PLUGIN_DIR   (PLUGIN_DIR = <build>/lib/inklearn/plugins)
//
// The model is built like the GMR baseline of method.md §4.1 is initialised: K equal time slices of
// 7 noisy demonstrations of a LASA-sized curve (t in 0..4 s, positions about +-40), each slice's
// sample mean and covariance. The timing does not depend on the data, only on K, D and Q.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "bench_util.hpp"
#include "inklearn/core/kinds/regressor.hpp"
#include "inklearn/core/loader.hpp"
#include "inklearn/core/mixture.hpp"
#include "inklearn/core/rng.hpp"

namespace {

constexpr int kComponents = 8;
constexpr int kQueries = 1000;
constexpr int kDemos = 7;
constexpr int kSamplesPerDemo = 1000;
constexpr double kDuration = 4.0;

inklearn::Mixture time_sliced_mixture() {
  inklearn::Rng rng(2);
  Eigen::MatrixXd samples(kDemos * kSamplesPerDemo, 3);
  for (int d = 0; d < kDemos; ++d) {
    const double wobble = 0.1 * rng.normal(), scale = 1.0 + 0.05 * rng.normal();
    for (int i = 0; i < kSamplesPerDemo; ++i) {
      const double t = kDuration * i / (kSamplesPerDemo - 1), s = t / kDuration;
      const double a = M_PI * (1.5 * s + wobble * s * (1 - s));
      samples.row(d * kSamplesPerDemo + i) << t, scale * 40.0 * std::cos(a) + 0.5 * rng.normal(),
          scale * 30.0 * std::sin(a) + 0.5 * rng.normal();
    }
  }
  std::vector<inklearn::Component> components;
  for (int k = 0; k < kComponents; ++k) {
    const double lo = kDuration * k / kComponents, hi = kDuration * (k + 1) / kComponents;
    std::vector<Eigen::Index> rows;
    for (Eigen::Index r = 0; r < samples.rows(); ++r)
      if (samples(r, 0) >= lo && (samples(r, 0) < hi || k == kComponents - 1)) rows.push_back(r);
    const Eigen::MatrixXd slice = samples(rows, Eigen::all);
    const Eigen::RowVector3d mean = slice.colwise().mean();
    const Eigen::MatrixXd centred = slice.rowwise() - mean;
    Eigen::Matrix3d cov = centred.transpose() * centred / static_cast<double>(slice.rows());
    cov.diagonal().array() += 1e-6;
    components.push_back(inklearn::Mixture::linear_component(
        static_cast<double>(slice.rows()) / static_cast<double>(samples.rows()), mean.transpose(), cov));
  }
  return inklearn::Mixture(3, components);
}

void print_anchor(const char* peer, double peer_seconds, double ours_seconds) {
  inklearn::bench::emit_anchor({{"task", "gmr_condition"}, {"N", kQueries}, {"K", kComponents}}, peer, peer_seconds,
                               ours_seconds);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s PLUGIN_DIR\n", argv[0]);
    return 2;
  }
  inklearn::PluginRegistry registry;
  registry.load_file(std::filesystem::path(argv[1]) / "inklearn_plugin_gmr.so");

  const inklearn::Mixture model = time_sliced_mixture();
  inklearn::RegressionQuery query;
  query.model = &model;
  query.input_dims = {0};
  query.output_dims = {1, 2};
  query.inputs = Eigen::VectorXd::LinSpaced(kQueries, 0.0, kDuration);

  double total_median = 0.0;
  for (const char* rule : {"total", "calinon-h2"}) {
    const auto gmr = registry.create_as<inklearn::Regressor>("gmr", {{"covariance", rule}});
    inklearn::RegressionResult result;
    const auto timing = inklearn::bench::time_it([&] { result = gmr->predict(query); }, 500, 20);
    inklearn::bench::emit({{"task", "gmr_condition"},
                           {"impl", "inklearn gmr"},
                           {"covariance", rule},
                           {"N", kQueries},
                           {"K", kComponents},
                           {"D", 3},
                           {"outputs", "mean + 2x2 covariance per query"},
                           {"goal_s", 2e-4}},
                          timing);
    if (std::string(rule) == "total") total_median = timing.median_s;
  }
  // Anchors from issue 2 (mean and covariance for the same task).
  print_anchor("pbdlib-python vectorised conditioning", 5e-4, total_median);
  print_anchor("gmr (python package)", 0.8, total_median);
  return 0;
}
