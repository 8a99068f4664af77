// Mixture-model benchmarks (one JSON line per measurement, see README.md):
//   mixture_bench fit     [--reps R]   every mixture plugin on 水 (all ink pixels), K = 7
//   mixture_bench scaling [--reps R]   S curve: N = 1e3..1e5 at K = 7, and K = 2..20 at N = 1e4
//   mixture_bench fuzzy                fgmm formulations vs acagmm on the 60 characters
//   mixture_bench auto                 components "auto" (BIC) on 水 for gmm, acagmm, fgmm
//   mixture_bench chars                acagmm and fgmm (or --impls a,b) on each of the 60 characters, K = 7
// Options: --plugins DIR (default: this build's plugin folder), --hanzi DIR (the <hex>.png images;
// default tests/data/hanzi, for the 60: render_check --out DIR over the installed package), --param NAME=VALUE
// (repeatable; VALUE is JSON or else a string; given to every plugin that declares NAME); for
// fuzzy also --variants a,b (names below); for fuzzy and chars --cpu-runs R (CPU time = least of
// R runs, default 2).
#include <algorithm>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench_util.hpp"
#include "ink.hpp"
#include "inklearn/core/loader.hpp"

namespace {

using inklearn::FitResult;
using inklearn::MixtureModel;
using nlohmann::json;
namespace fs = std::filesystem;

double thread_cpu() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Bench {
  inklearn::PluginRegistry registry;
  fs::path hanzi;
  int reps = 5;
  int cpu_runs = 2;                                     // fuzzy study: CPU time = least of this many runs
  std::vector<std::string> only;                        // fuzzy study: variant names to run (empty: all)
  std::vector<std::string> impls = {"acagmm", "fgmm"};  // chars task
  json extra = json::object();  // --param: added to the params of every plugin that declares them

  std::vector<std::string> mixture_plugins() const {
    std::vector<std::string> ids;
    for (const auto& p : registry.plugins())
      if (p.descriptor->kind == inklearn::PluginKind::kMixtureModel) ids.emplace_back(p.descriptor->id);
    std::sort(ids.begin(), ids.end());
    return ids;
  }

  // params plus the --param entries that plugin `id` declares.
  json with_extra(const std::string& id, json params) const {
    for (const auto& p : registry.plugins()) {
      if (p.descriptor->id != id) continue;
      for (std::size_t i = 0; i < p.descriptor->n_params; ++i) {
        const std::string name = p.descriptor->params[i].name;
        if (extra.contains(name)) params[name] = extra[name];
      }
    }
    return params;
  }

  FitResult fit_once(const std::string& id, const json& params, const Eigen::MatrixXd& X, double* cpu = nullptr) const {
    const auto model = registry.create_as<MixtureModel>(id, with_extra(id, params));
    inklearn::RunContext ctx;
    ctx.seed = 1;
    const double c0 = thread_cpu();
    FitResult r = model->fit(X, ctx);
    if (cpu != nullptr) *cpu = thread_cpu() - c0;
    return r;
  }

  // A fit and the least CPU time of `runs` identical runs (robust to other load on the machine).
  FitResult fit_min_cpu(const std::string& id, const json& params, const Eigen::MatrixXd& X, int runs,
                        double& cpu) const {
    FitResult r = fit_once(id, params, X, &cpu);
    for (int i = 1; i < runs; ++i) {
      double c = 0.0;
      fit_once(id, params, X, &c);
      cpu = std::min(cpu, c);
    }
    return r;
  }

  // Times repeated fits; emits wall timing, CPU median, iterations and per-iteration time.
  void time_fit(const std::string& task, const std::string& id, const std::string& data, const json& params,
                const Eigen::MatrixXd& X) const {
    FitResult last;
    std::vector<double> cpu;
    const auto t = inklearn::bench::time_it(
        [&] {
          double c = 0.0;
          last = fit_once(id, params, X, &c);
          cpu.push_back(c);
        },
        reps, 1);
    cpu.erase(cpu.begin());  // the warm-up run
    const double cpu_med = median(cpu);
    // Initialisation + one iteration + final evaluation: a fit with max_iter = 1 (least of 2).
    json one = params;
    one["max_iter"] = 1;
    double init_cpu = 0.0;
    fit_min_cpu(id, one, X, 2, init_cpu);
    json f = {{"task", task},
              {"impl", id},
              {"data", data},
              {"n", X.rows()},
              {"k", params.at("components")},
              {"iterations", last.iterations},
              {"log_likelihood", last.mixture.log_likelihood(X)},
              {"cpu_median_s", cpu_med},
              {"cpu_init_s", init_cpu},
              {"cpu_per_iter_s", (cpu_med - init_cpu) / std::max(1, last.iterations - 1)}};
    if (last.details.contains("curved_components")) f["curved_components"] = last.details["curved_components"];
    if (!extra.empty()) f["params"] = with_extra(id, json::object());
    inklearn::bench::emit(f, t);
  }

  Eigen::MatrixXd water() const { return inklearn::bench::ink_pixels((hanzi / "6c34.png").string()); }

  void fit_task() const {
    const Eigen::MatrixXd X = water();
    for (const auto& id : mixture_plugins()) time_fit("fit_water", id, "6c34", {{"components", 7}}, X);
  }

  void scaling_task() const {
    const std::vector<std::string> ids = mixture_plugins();
    for (const int n : {1000, 3000, 10000, 30000, 100000}) {
      const Eigen::MatrixXd X = inklearn::bench::s_curve(n, 7);
      for (const auto& id : ids) time_fit("scaling_n", id, "s_curve", {{"components", 7}}, X);
    }
    const Eigen::MatrixXd X = inklearn::bench::s_curve(10000, 7);
    for (const int k : {2, 4, 7, 10, 14, 20})
      for (const auto& id : ids) time_fit("scaling_k", id, "s_curve", {{"components", k}}, X);
  }

  // fgmm formulations against acagmm at K = 7, same seed; ratios where the final logL agree (1e-4
  // relative) and over all characters. CPU time: the least of 2 identical runs, acagmm timed right
  // before each fgmm fit so that drifting load on a shared machine cancels.
  void fuzzy_task() const {
    const std::vector<std::pair<std::string, json>> variants = {
        {"m2_probability", {{"fuzzy_m", 2.0}}},
        {"m1.5_probability", {{"fuzzy_m", 1.5}}},
        {"m1.2_probability", {{"fuzzy_m", 1.2}}},
        {"m1.5_double_inverse", {{"fuzzy_m", 1.5}, {"fuzzy_exponent", "double_inverse"}}},
        {"m2_neg_log", {{"fuzzy_m", 2.0}, {"fuzzy_dissimilarity", "neg_log"}}},
        {"m1.5_neg_log", {{"fuzzy_m", 1.5}, {"fuzzy_dissimilarity", "neg_log"}}},
        {"m1.5_distance", {{"fuzzy_m", 1.5}, {"fuzzy_dissimilarity", "distance"}}},
        {"m1.5_fixed5", {{"fuzzy_m", 1.5}, {"fuzzy_schedule", "fixed"}, {"fuzzy_iterations", 5}}},
        {"m1.2_fixed3", {{"fuzzy_m", 1.2}, {"fuzzy_schedule", "fixed"}, {"fuzzy_iterations", 3}}},
        {"m1.5_only", {{"fuzzy_m", 1.5}, {"fuzzy_schedule", "only"}}},
        {"m1.8_only", {{"fuzzy_m", 1.8}, {"fuzzy_schedule", "only"}}},
        {"m2_only", {{"fuzzy_m", 2.0}, {"fuzzy_schedule", "only"}}},
    };
    const std::vector<fs::path> files = characters();
    struct Base {
      Eigen::MatrixXd X;
      double logl;
      int iterations;
    };
    std::vector<Base> base;
    for (const auto& f : files) {
      Base b{inklearn::bench::ink_pixels(f.string()), 0, 0};
      const FitResult r = fit_once("acagmm", {{"components", 7}}, b.X);
      b.logl = r.mixture.log_likelihood(b.X);
      b.iterations = r.iterations;
      base.push_back(std::move(b));
    }
    for (const auto& [name, extra] : variants) {
      if (!only.empty() && std::find(only.begin(), only.end(), name) == only.end()) continue;
      std::vector<double> it_all, cpu_all, it_eq, cpu_eq;
      for (std::size_t i = 0; i < files.size(); ++i) {
        json params = extra;
        params["components"] = 7;
        double cpu = 0.0, base_cpu = 0.0;
        fit_min_cpu("acagmm", {{"components", 7}}, base[i].X, cpu_runs, base_cpu);  // timed next to fgmm
        const FitResult r = fit_min_cpu("fgmm", params, base[i].X, cpu_runs, cpu);
        const double logl = r.mixture.log_likelihood(base[i].X);
        const bool equal = std::abs(logl - base[i].logl) <= 1e-4 * std::abs(base[i].logl);
        const double ri = static_cast<double>(r.iterations) / base[i].iterations, rc = cpu / base_cpu;
        it_all.push_back(ri);
        cpu_all.push_back(rc);
        if (equal) {
          it_eq.push_back(ri);
          cpu_eq.push_back(rc);
        }
        std::cout << json{{"task", "fuzzy_char"},
                          {"variant", name},
                          {"image", files[i].filename().string()},
                          {"n", base[i].X.rows()},
                          {"acagmm_iterations", base[i].iterations},
                          {"fgmm_iterations", r.iterations},
                          {"fuzzy_iterations", r.details.value("fuzzy_iterations", 0)},
                          {"acagmm_cpu_s", base_cpu},
                          {"fgmm_cpu_s", cpu},
                          {"acagmm_log_likelihood", base[i].logl},
                          {"fgmm_log_likelihood", logl},
                          {"equal_log_likelihood", equal}}
                         .dump()
                  << std::endl;
      }
      std::cout << json{{"task", "fuzzy_summary"},
                        {"variant", name},
                        {"params", extra},
                        {"characters", files.size()},
                        {"equal_log_likelihood", it_eq.size()},
                        {"median_iteration_ratio_equal", median(it_eq)},
                        {"median_cpu_ratio_equal", median(cpu_eq)},
                        {"median_iteration_ratio_all", median(it_all)},
                        {"median_cpu_ratio_all", median(cpu_all)}}
                       .dump()
                << std::endl;
    }
  }

  std::vector<fs::path> characters() const {
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(hanzi))
      if (e.path().extension() == ".png") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    return files;
  }

  // One line per (plugin, character) at K = 7: iterations, final logL, least CPU of cpu_runs.
  void chars_task() const {
    for (const auto& f : characters()) {
      const Eigen::MatrixXd X = inklearn::bench::ink_pixels(f.string());
      for (const auto& id : impls) {
        double cpu = 0.0;
        const FitResult r = fit_min_cpu(id, {{"components", 7}}, X, cpu_runs, cpu);
        json line = {{"task", "chars"},
                     {"impl", id},
                     {"image", f.filename().string()},
                     {"n", X.rows()},
                     {"iterations", r.iterations},
                     {"log_likelihood", r.mixture.log_likelihood(X)},
                     {"cpu_s", cpu},
                     {"params", with_extra(id, json::object())}};
        if (r.details.contains("guard_kept")) line["guard_kept"] = r.details["guard_kept"];
        std::cout << line.dump() << std::endl;
      }
    }
  }

  void auto_task() const {
    const Eigen::MatrixXd X = water();
    for (const auto& id : {"gmm", "acagmm", "fgmm"}) {
      if (!registry.contains(id)) continue;
      double cpu = 0.0;
      const FitResult r =
          fit_once(id, {{"components", "auto"}, {"components_min", 1}, {"components_max", 30}}, X, &cpu);
      std::cout << json{{"task", "auto_water"},
                        {"impl", id},
                        {"chosen_k", r.mixture.size()},
                        {"bic", r.mixture.bic(X)},
                        {"log_likelihood", r.mixture.log_likelihood(X)},
                        {"cpu_s", cpu},
                        {"details", r.details}}
                       .dump()
                << std::endl;
    }
  }
};

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) {
    std::cerr << "usage: mixture_bench fit|scaling|fuzzy|auto|chars [--reps R] [--plugins DIR] [--hanzi DIR]"
                 " [--param NAME=VALUE] [--variants a,b] [--impls a,b] [--cpu-runs R]\n";
    return 2;
  }
  Bench b;
  fs::path plugins = INKLEARN_PLUGIN_DIR;
  b.hanzi = fs::path(INKLEARN_SOURCE_DIR) / "tests" / "data" / "hanzi";
  for (std::size_t i = 1; i + 1 < args.size(); i += 2) {
    if (args[i] == "--reps")
      b.reps = std::stoi(args[i + 1]);
    else if (args[i] == "--plugins")
      plugins = args[i + 1];
    else if (args[i] == "--hanzi")
      b.hanzi = args[i + 1];
    else if (args[i] == "--cpu-runs")
      b.cpu_runs = std::stoi(args[i + 1]);
    else if (args[i] == "--variants") {
      std::stringstream list(args[i + 1]);
      for (std::string v; std::getline(list, v, ',');) b.only.push_back(v);
    } else if (args[i] == "--impls") {
      std::stringstream list(args[i + 1]);
      b.impls.clear();
      for (std::string v; std::getline(list, v, ',');) b.impls.push_back(v);
    } else if (args[i] == "--param") {
      const std::string& kv = args[i + 1];
      const std::size_t eq = kv.find('=');
      if (eq == std::string::npos) {
        std::cerr << "--param needs NAME=VALUE, got '" << kv << "'\n";
        return 2;
      }
      const std::string value = kv.substr(eq + 1);
      b.extra[kv.substr(0, eq)] = json::accept(value) ? json::parse(value) : json(value);
    }
  }
  b.registry.add_directory(plugins);
  const std::string task = args[0];
  if (task == "fit")
    b.fit_task();
  else if (task == "scaling")
    b.scaling_task();
  else if (task == "fuzzy")
    b.fuzzy_task();
  else if (task == "auto")
    b.auto_task();
  else if (task == "chars")
    b.chars_task();
  else {
    std::cerr << "unknown task '" << task << "'\n";
    return 2;
  }
  return 0;
}
