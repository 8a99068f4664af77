/// \file gmm.cpp
/// Plugin "gmm": a full-covariance Gaussian mixture fitted by EM, started from k-means++ (or
/// random seeds, or a given mixture), with BIC model selection for `components: "auto"`.
/// The EM engine is em.hpp, the initialisation kmeans.hpp; see ../README.md for the parameters,
/// the stopping rule and the policy for degenerate components.
#include <cmath>
#include <cstdint>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "em.hpp"
#include "inklearn/core/errors.hpp"
#include "inklearn/core/json_schema.hpp"
#include "inklearn/core/kinds/mixture_model.hpp"
#include "inklearn/core/mixture.hpp"
#include "inklearn/core/plugin.hpp"
#include "inklearn/core/rng.hpp"
#include "kmeans.hpp"

namespace inklearn::gmm_plugin {
namespace {

/// The parameter table (shared names with every mixture plugin: components, max_iter, tol, seed,
/// reg_covar).
constexpr ParamSpec kParams[] = {
    {"components", ParamType::kInteger, "\"auto\"", 1, 1000, nullptr, true,
     "Number of Gaussian components K, or \"auto\": the K in [components_min, components_max] with "
     "the lowest BIC (with init = \"mixture\", \"auto\" takes K from the file)."},
    {"components_min", ParamType::kInteger, "1", 1, 1000, nullptr, false,
     "Smallest K tried when components is \"auto\"."},
    {"components_max", ParamType::kInteger, "10", 1, 1000, nullptr, false,
     "Largest K tried when components is \"auto\" (capped at the number of samples)."},
    {"max_iter", ParamType::kInteger, "300", 0, 1000000, nullptr, false,
     "Maximum number of EM iterations (M-steps); 0 only evaluates the initial mixture."},
    {"tol", ParamType::kNumber, "1e-6", 0, 1, nullptr, false,
     "Stop when |L_t - L_{t-1}| < tol |L_{t-1}| for the total log-likelihood L; 0 runs exactly max_iter "
     "iterations."},
    {"seed", ParamType::kInteger, "0", 0, 9007199254740991.0, nullptr, false,
     "Seed of the k-means initialisation; 0 uses the run's seed. Equal seeds give identical fits."},
    {"reg_covar", ParamType::kNumber, "1e-6", 0, 1e12, nullptr, false,
     "Added to every covariance diagonal (squared data units) after each M-step; keeps covariances "
     "positive definite for duplicate, collinear or few samples."},
    {"init", ParamType::kEnum, "\"kmeans++\"", 0, 0, "kmeans++|random|mixture", false,
     "Start of EM: k-means seeded by greedy k-means++, k-means seeded by K distinct random samples, or "
     "the mixture in init_mixture."},
    {"init_mixture", ParamType::kString, "\"\"", 0, 0, nullptr, false,
     "Path of a mixture JSON (the format of Mixture::to_json) to start from when init is \"mixture\"; "
     "its covariances are used as given."},
    {"n_init", ParamType::kInteger, "10", 1, 1000, nullptr, false,
     "Number of k-means restarts; the partition with the lowest sum of squared distances starts EM."},
    {"kmeans_iter", ParamType::kInteger, "100", 0, 100000, nullptr, false,
     "Maximum Lloyd iterations per k-means restart (0: the seeds' own partition)."},
    {"accelerate", ParamType::kEnum, "\"none\"", 0, 0, "none|squarem", false,
     "EM route to the fixed point: plain EM steps, or SQUAREM extrapolation every two steps (same "
     "stopping rule on plain steps, usually several times fewer passes on slowly converging data)."},
};

/// How EM is started.
enum class Init { kKMeansPlusPlus, kRandom, kMixture };

/// The validated parameters of one instance.
struct Settings {
  bool auto_components = true;
  int components = 0;  ///< fixed K (when !auto_components)
  int components_min = 1;
  int components_max = 10;
  EmOptions em;
  std::uint64_t seed = 0;
  Init init = Init::kKMeansPlusPlus;
  std::string init_name;
  std::string init_path;
  std::vector<Gaussian> start;  ///< the init_mixture components (init = mixture)
  int n_init = 10;
  int kmeans_iter = 100;
};

/// Reads the init_mixture file. \throws ConfigError naming the file and what is wrong.
std::vector<Gaussian> read_start(const std::string& path) {
  Mixture m;
  try {
    m = Mixture::from_json(read_json_file(path));
    m.validate();
  } catch (const ConfigError&) {
    throw;
  } catch (const Error& e) {
    throw ConfigError("init_mixture '" + path + "': " + e.what());
  }
  std::vector<Gaussian> start;
  for (int k = 0; k < m.size(); ++k) {
    if (m[k].type != AxisType::kLinear)
      throw ConfigError("init_mixture '" + path + "': component " + std::to_string(k) +
                        " is curved; gmm starts only from linear (Gaussian) components");
    start.push_back(Gaussian{m[k].weight, m[k].mean, m[k].covariance});
  }
  return start;
}

Settings parse_settings(const Params& p) {
  Settings s;
  s.auto_components = p.is_auto("components");
  if (!s.auto_components) s.components = static_cast<int>(p.integer("components"));
  s.components_min = static_cast<int>(p.integer("components_min"));
  s.components_max = static_cast<int>(p.integer("components_max"));
  if (s.components_min > s.components_max)
    throw ConfigError("components_min (" + std::to_string(s.components_min) + ") is larger than components_max (" +
                      std::to_string(s.components_max) + ")");
  s.em.max_iter = static_cast<int>(p.integer("max_iter"));
  s.em.tol = p.number("tol");
  s.em.reg_covar = p.number("reg_covar");
  s.seed = static_cast<std::uint64_t>(p.integer("seed"));
  s.init_name = p.string("init");
  s.init = s.init_name == "mixture" ? Init::kMixture : s.init_name == "random" ? Init::kRandom : Init::kKMeansPlusPlus;
  s.init_path = p.string("init_mixture");
  s.n_init = static_cast<int>(p.integer("n_init"));
  s.kmeans_iter = static_cast<int>(p.integer("kmeans_iter"));
  s.em.squarem = p.string("accelerate") == "squarem";
  if (s.init == Init::kMixture) {
    if (s.init_path.empty()) throw ConfigError("init is \"mixture\" but init_mixture names no file");
    s.start = read_start(s.init_path);
    const int k = static_cast<int>(s.start.size());
    if (!s.auto_components && s.components != k)
      throw ConfigError("components is " + std::to_string(s.components) + " but init_mixture '" + s.init_path +
                        "' has " + std::to_string(k) + " components");
    s.auto_components = false;
    s.components = k;
  } else if (!s.init_path.empty()) {
    throw ConfigError("init_mixture is set but init is \"" + s.init_name +
                      "\"; use init = \"mixture\" to start from it");
  }
  return s;
}

/// The k-means seed of a K-component fit: a fixed-K fit and the same K inside "auto" agree.
std::uint64_t seed_for(std::uint64_t seed, int k) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * static_cast<std::uint64_t>(k);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

/// One fitted candidate K.
struct Candidate {
  int k = 0;
  EmOutcome em;
  double bic = 0.0;
  double kmeans_sse = std::numeric_limits<double>::quiet_NaN();
};

/// Free parameters of a K-component full-covariance mixture in D dimensions (as Mixture).
double free_parameters(int k, Eigen::Index d) {
  return static_cast<double>(k - 1) + static_cast<double>(k) * static_cast<double>(d + d * (d + 1) / 2);
}

Candidate fit_components(const Samples& x, int k, const Settings& s, std::uint64_t seed, const RunContext& ctx) {
  if (x.rows() < k)
    throw DataError("gmm: " + std::to_string(x.rows()) + " samples cannot be fitted with " + std::to_string(k) +
                    " components (a mixture needs at least as many samples as components); use fewer "
                    "components or more samples");
  Candidate c;
  c.k = k;
  std::vector<Gaussian> start;
  if (s.init == Init::kMixture) {
    if (s.start.front().mean.size() != x.cols())
      throw DataError("gmm: init_mixture '" + s.init_path + "' is " + std::to_string(s.start.front().mean.size()) +
                      "-D but the samples are " + std::to_string(x.cols()) + "-D");
    start = s.start;
  } else {
    Rng rng(seed_for(seed, k));
    const Clustering clusters = kmeans(x, k, s.init == Init::kRandom ? Seeding::kRandom : Seeding::kKMeansPlusPlus,
                                       s.n_init, s.kmeans_iter, rng);
    c.kmeans_sse = clusters.sse;
    start = gaussians_from_labels(x, clusters, s.em.reg_covar);
  }
  Em em(x, k, s.em.reg_covar);
  c.em = em.run(std::move(start), s.em, ctx);
  c.bic = -2.0 * c.em.best_log_likelihood + free_parameters(k, x.cols()) * std::log(static_cast<double>(x.rows()));
  return c;
}

nlohmann::json candidate_json(const Candidate& c) {
  return {{"k", c.k},
          {"bic", c.bic},
          {"loglik", c.em.best_log_likelihood},
          {"iterations", c.em.iterations},
          {"converged", c.em.converged}};
}

/// The gmm plugin instance.
class Gmm final : public MixtureModel {
 public:
  explicit Gmm(Settings settings) : s_(std::move(settings)) {}

 protected:
  FitResult do_fit(const Samples& x, const RunContext& ctx) override {
    const std::uint64_t seed = s_.seed != 0 ? s_.seed : ctx.seed;
    std::vector<Candidate> candidates;
    if (s_.auto_components) {
      if (s_.components_min > x.rows())
        throw DataError("gmm: components_min is " + std::to_string(s_.components_min) + " but there are only " +
                        std::to_string(x.rows()) + " samples (a mixture needs at least one per component)");
      const int k_max = static_cast<int>(std::min<Eigen::Index>(s_.components_max, x.rows()));
      for (int k = s_.components_min; k <= k_max; ++k) {
        ctx.report("model-selection", static_cast<double>(k - s_.components_min) / (k_max - s_.components_min + 1),
                   "K = " + std::to_string(k));
        candidates.push_back(fit_components(x, k, s_, seed, ctx));
      }
    } else {
      candidates.push_back(fit_components(x, s_.components, s_, seed, ctx));
    }
    std::size_t chosen = 0;
    for (std::size_t i = 1; i < candidates.size(); ++i)
      if (candidates[i].bic < candidates[chosen].bic) chosen = i;
    Candidate& best = candidates[chosen];

    std::vector<Component> components;
    for (const Gaussian& g : best.em.best) components.push_back(Mixture::linear_component(g.weight, g.mean, g.cov));
    FitResult r;
    r.mixture = Mixture(static_cast<int>(x.cols()), std::move(components));
    r.log_likelihood_trace = std::move(best.em.trace);
    r.iterations = best.em.iterations;
    r.converged = best.em.converged;
    nlohmann::json all = nlohmann::json::array();
    for (const Candidate& c : candidates) all.push_back(candidate_json(c));
    r.details = {{"k", best.k},
                 {"bic", best.bic},
                 {"log_likelihood", best.em.best_log_likelihood},
                 {"initial_log_likelihood", best.em.initial_log_likelihood},
                 {"reseeded", best.em.reseeded},
                 {"init", s_.init_name},
                 {"seed", seed},
                 {"k_candidates", all}};
    if (!std::isnan(best.kmeans_sse)) r.details["kmeans_sse"] = best.kmeans_sse;
    return r;
  }

 private:
  Settings s_;
};

Plugin* create(const Params& params) { return new Gmm(parse_settings(params)); }

const PluginDescriptor kDescriptor{
    kAbiVersion,
    PluginKind::kMixtureModel,
    "gmm",
    "1.1.0",
    "Gaussian mixture, full covariances, EM from k-means++ (BIC for components: \"auto\")",
    INKLEARN_BUILD_ID,
    kParams,
    std::size(kParams),
    &create,
};

}  // namespace
}  // namespace inklearn::gmm_plugin

INKLEARN_PLUGIN(inklearn::gmm_plugin::kDescriptor)
