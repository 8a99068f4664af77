// GMM EM benchmark: full covariances, D = 3, K = 8, N in {1e3, 1e4, 1e5}, exactly `--iters` (100)
// EM iterations from the same initialisation, one thread.
//
// For each N it draws the first N samples of a fixed-seed synthetic 8-component 3-D mixture,
// initialises with the inklearn gmm plugin's own k-means++ (max_iter = 0) and writes the samples
// and that initial mixture to --out (data_<N>.csv, init_<N>.json) for sklearn_gmm.py. Then it
// times, from that start:
//   - inklearn `gmm`, loaded through PluginRegistry, init = "mixture", tol = 0;
//   - Armadillo gmm_full: set_params from the same start, learn(keep_existing, km_iter = 0).
// and finally runs the plugin at tol = 1e-6 from the same start (iterations, final log-likelihood).
// Prints one JSON line per measurement (bench_util.hpp).
//
// Usage: gmm_em_bench --out DIR [--sizes 1000,10000,100000] [--iters 100] [--reps-scale 1.0]
//                     [--plugin-dir DIR]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <armadillo>
#include <nlohmann/json.hpp>

#include "common/bench_util.hpp"
#include "inklearn/core/loader.hpp"
#include "inklearn/core/mixture.hpp"
#include "inklearn/core/rng.hpp"

namespace {

constexpr int kDim = 3;
constexpr int kComponents = 8;
constexpr double kRegCovar = 1e-6;

/// The fixed synthetic mixture: means uniform in [-6, 6]^3, covariances A A^T / 3 + 0.3 I with
/// normal A, weights uniform in [0.5, 1.5] normalised. Moderate overlap, so EM keeps moving.
inklearn::Mixture truth() {
  inklearn::Rng rng(20240501);
  std::vector<inklearn::Component> comps;
  std::vector<double> weights;
  for (int k = 0; k < kComponents; ++k) weights.push_back(0.5 + rng.uniform());
  double total = 0.0;
  for (double w : weights) total += w;
  for (int k = 0; k < kComponents; ++k) {
    Eigen::VectorXd mean(kDim);
    for (int j = 0; j < kDim; ++j) mean[j] = -6.0 + 12.0 * rng.uniform();
    Eigen::MatrixXd a(kDim, kDim);
    for (int i = 0; i < kDim; ++i)
      for (int j = 0; j < kDim; ++j) a(i, j) = rng.normal();
    const Eigen::MatrixXd cov = a * a.transpose() / 3.0 + 0.3 * Eigen::MatrixXd::Identity(kDim, kDim);
    comps.push_back(inklearn::Mixture::linear_component(weights[static_cast<std::size_t>(k)] / total, mean, cov));
  }
  return inklearn::Mixture(kDim, comps);
}

/// n samples of `m` (fixed seed; the first N of a larger draw are the same samples).
Eigen::MatrixXd draw(const inklearn::Mixture& m, Eigen::Index n) {
  inklearn::Rng rng(7);
  std::vector<Eigen::MatrixXd> chol;
  for (const auto& c : m.components()) chol.push_back(Eigen::LLT<Eigen::MatrixXd>(c.covariance).matrixL());
  Eigen::MatrixXd x(n, m.dim());
  Eigen::VectorXd z(m.dim());
  for (Eigen::Index i = 0; i < n; ++i) {
    double u = rng.uniform();
    int k = 0;
    while (k + 1 < m.size() && u >= m[k].weight) u -= m[k++].weight;
    for (int j = 0; j < m.dim(); ++j) z[j] = rng.normal();
    x.row(i) = (m[k].mean + chol[static_cast<std::size_t>(k)] * z).transpose();
  }
  return x;
}

void write_csv(const std::filesystem::path& path, const Eigen::MatrixXd& x) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) throw std::runtime_error("cannot write " + path.string());
  for (Eigen::Index i = 0; i < x.rows(); ++i)
    for (Eigen::Index j = 0; j < x.cols(); ++j) std::fprintf(f, j + 1 < x.cols() ? "%.17g," : "%.17g\n", x(i, j));
  std::fclose(f);
}

/// Armadillo model with the parameters of `m`.
arma::gmm_full to_armadillo(const inklearn::Mixture& m) {
  arma::mat means(kDim, kComponents);
  arma::cube covs(kDim, kDim, kComponents);
  arma::rowvec hefts(kComponents);
  for (int k = 0; k < kComponents; ++k) {
    hefts[k] = m[k].weight;
    for (int i = 0; i < kDim; ++i) {
      means(i, k) = m[k].mean[i];
      for (int j = 0; j < kDim; ++j) covs(i, j, k) = m[k].covariance(i, j);
    }
  }
  arma::gmm_full g;
  g.set_params(means, covs, hefts);
  return g;
}

/// EM iterations Armadillo actually ran (it stops early when the mean log-likelihood changes by
/// less than machine epsilon): counted from its verbose output, in an untimed run.
int armadillo_iterations(const inklearn::Mixture& start, const arma::mat& data, int iters) {
  std::ostringstream log;
  std::streambuf* saved = std::cout.rdbuf(log.rdbuf());
  arma::gmm_full g = to_armadillo(start);
  g.learn(data, kComponents, arma::eucl_dist, arma::keep_existing, 0, static_cast<arma::uword>(iters), kRegCovar, true);
  std::cout.rdbuf(saved);
  int count = 0;
  std::string line;
  std::istringstream lines(log.str());
  while (std::getline(lines, line))
    if (line.find("EM: iteration:") != std::string::npos) ++count;
  return count;
}

/// Process CPU seconds so far.
double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// inklearn::bench::time_it (wall clock) plus the median process CPU seconds of the timed runs:
/// the CPU figure does not grow when other jobs share the cores, the wall figure does.
template <class F>
std::pair<inklearn::bench::Timing, double> time_with_cpu(F&& body, int reps, int warmup = 1) {
  std::vector<double> cpu;
  const auto timing = inklearn::bench::time_it(
      [&] {
        const double start = cpu_seconds();
        body();
        cpu.push_back(cpu_seconds() - start);
      },
      reps, warmup);
  cpu.erase(cpu.begin(), cpu.begin() + warmup);
  std::sort(cpu.begin(), cpu.end());
  const std::size_t n = cpu.size();
  return {timing, n % 2 ? cpu[n / 2] : 0.5 * (cpu[n / 2 - 1] + cpu[n / 2])};
}

int reps_for(Eigen::Index n, double scale) {
  const int base = n <= 1000 ? 15 : n <= 10000 ? 7 : 5;
  return std::max(1, static_cast<int>(std::lround(base * scale)));
}

std::vector<Eigen::Index> parse_sizes(const std::string& text) {
  std::vector<Eigen::Index> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(static_cast<Eigen::Index>(std::stod(item)));
  return out;
}

struct Options {
  std::filesystem::path out_dir;
  std::filesystem::path plugin_dir = INKLEARN_BENCH_PLUGIN_DIR;
  std::vector<Eigen::Index> sizes = {1000, 10000, 100000};
  int iters = 100;
  double reps_scale = 1.0;
};

/// The options of the command line, or nothing (after a message on stderr) when it is wrong.
std::optional<Options> parse_options(int argc, char** argv) {
  Options o;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i], value = argv[i + 1];
    if (key == "--out")
      o.out_dir = value;
    else if (key == "--plugin-dir")
      o.plugin_dir = value;
    else if (key == "--sizes")
      o.sizes = parse_sizes(value);
    else if (key == "--iters")
      o.iters = std::stoi(value);
    else if (key == "--reps-scale")
      o.reps_scale = std::stod(value);
    else {
      std::fprintf(stderr, "gmm_em_bench: unknown option %s\n", key.c_str());
      return std::nullopt;
    }
  }
  if (o.out_dir.empty()) {
    std::fprintf(stderr,
                 "usage: gmm_em_bench --out DIR [--sizes 1000,10000,100000] [--iters 100] [--reps-scale 1]"
                 " [--plugin-dir DIR]\n");
    return std::nullopt;
  }
  return o;
}

/// What the measurements at one sample size share: the samples, the initial mixture (and its
/// file), the repetitions and the fields every line of the size has.
struct SizeRun {
  Eigen::MatrixXd x;
  inklearn::Mixture start;
  std::filesystem::path init_path;
  int reps = 1;
  nlohmann::json common;
};

/// inklearn, exactly `iters` iterations.
void time_inklearn_fixed(const inklearn::PluginRegistry& registry, const inklearn::RunContext& ctx, const SizeRun& r,
                         int iters) {
  const auto plugin = registry.create_as<inklearn::MixtureModel>("gmm", {{"init", "mixture"},
                                                                         {"init_mixture", r.init_path.string()},
                                                                         {"max_iter", iters},
                                                                         {"tol", 0},
                                                                         {"reg_covar", kRegCovar}});
  inklearn::FitResult fitted;
  const auto [t_ink, cpu_ink] = time_with_cpu([&] { fitted = plugin->fit(r.x, ctx); }, r.reps);
  nlohmann::json line = r.common;
  line["task"] = "gmm_em_fixed_iters";
  line["impl"] = "inklearn";
  line["iterations"] = fitted.iterations;
  line["per_iter_median_s"] = t_ink.median_s / fitted.iterations;
  line["cpu_per_iter_median_s"] = cpu_ink / fitted.iterations;
  line["final_loglik"] = fitted.log_likelihood_trace.back();
  inklearn::bench::emit(line, t_ink);
}

/// Armadillo gmm_full from the same start.
void time_armadillo(const SizeRun& r, int iters) {
  const Eigen::Index n = r.x.rows();
  arma::mat data(kDim, static_cast<arma::uword>(n));
  for (Eigen::Index i = 0; i < n; ++i)
    for (int j = 0; j < kDim; ++j) data(static_cast<arma::uword>(j), static_cast<arma::uword>(i)) = r.x(i, j);
  arma::gmm_full arma_model;
  const auto [t_arma, cpu_arma] = time_with_cpu(
      [&] {
        arma_model = to_armadillo(r.start);
        if (!arma_model.learn(data, kComponents, arma::eucl_dist, arma::keep_existing, 0,
                              static_cast<arma::uword>(iters), kRegCovar, false))
          throw std::runtime_error("Armadillo gmm_full::learn failed");
      },
      r.reps);
  const int arma_iters = armadillo_iterations(r.start, data, iters);
  nlohmann::json line = r.common;
  line["task"] = "gmm_em_fixed_iters";
  line["impl"] = "armadillo";
  line["iterations"] = arma_iters;
  line["per_iter_median_s"] = t_arma.median_s / arma_iters;
  line["cpu_per_iter_median_s"] = cpu_arma / arma_iters;
  line["final_loglik"] = arma_model.sum_log_p(data);
  inklearn::bench::emit(line, t_arma);
}

/// inklearn to convergence at tol = 1e-6 (relative change of the total log-likelihood).
void time_inklearn_tol(const inklearn::PluginRegistry& registry, const inklearn::RunContext& ctx, const SizeRun& r) {
  const auto converging = registry.create_as<inklearn::MixtureModel>("gmm", {{"init", "mixture"},
                                                                             {"init_mixture", r.init_path.string()},
                                                                             {"max_iter", 100000},
                                                                             {"tol", 1e-6},
                                                                             {"reg_covar", kRegCovar}});
  inklearn::FitResult fitted;
  const auto t_tol = inklearn::bench::time_it([&] { fitted = converging->fit(r.x, ctx); }, std::max(1, r.reps / 2), 0);
  nlohmann::json line = r.common;
  line["task"] = "gmm_em_tol";
  line["impl"] = "inklearn";
  line["tol"] = 1e-6;
  line["tol_rule"] = "|L_t - L_{t-1}| < tol |L_{t-1}|, L = total log-likelihood";
  line["iterations"] = fitted.iterations;
  line["converged"] = fitted.converged;
  line["final_loglik"] = fitted.details.at("log_likelihood");
  line["mean_loglik"] = fitted.details.at("log_likelihood").get<double>() / static_cast<double>(r.x.rows());
  inklearn::bench::emit(line, t_tol);
}

/// The first n samples of `all` and their k-means++ start, written to DIR for sklearn_gmm.py.
SizeRun prepare_size(const inklearn::PluginRegistry& registry, const inklearn::RunContext& ctx,
                     const Eigen::MatrixXd& all, Eigen::Index n, const Options& o) {
  SizeRun r;
  r.x = all.topRows(n);
  const std::string tag = std::to_string(n);
  write_csv(o.out_dir / ("data_" + tag + ".csv"), r.x);
  const auto initialiser = registry.create_as<inklearn::MixtureModel>(
      "gmm", {{"components", kComponents}, {"max_iter", 0}, {"seed", 7}, {"reg_covar", kRegCovar}});
  r.start = initialiser->fit(r.x, ctx).mixture;
  r.init_path = o.out_dir / ("init_" + tag + ".json");
  std::ofstream(r.init_path) << r.start.to_json().dump();
  r.reps = reps_for(n, o.reps_scale);
  r.common = {{"N", n}, {"D", kDim}, {"K", kComponents}, {"threads", 1}};
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  const std::optional<Options> options = parse_options(argc, argv);
  if (!options) return 2;
  const Options& o = *options;
  std::filesystem::create_directories(o.out_dir);

  inklearn::PluginRegistry registry;
  registry.load_file(o.plugin_dir / "inklearn_plugin_gmm.so");
  inklearn::RunContext ctx;
  const inklearn::Mixture model = truth();
  const Eigen::MatrixXd all = draw(model, *std::max_element(o.sizes.begin(), o.sizes.end()));

  for (const Eigen::Index n : o.sizes) {
    const SizeRun r = prepare_size(registry, ctx, all, n, o);
    time_inklearn_fixed(registry, ctx, r, o.iters);
    time_armadillo(r, o.iters);
    time_inklearn_tol(registry, ctx, r);
  }
  return 0;
}
