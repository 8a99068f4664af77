// The plugin parameters of the curved-axis engine and their translation to Options
// (acagmm, fgmm and fgmm-ceres declare these tables).
#include <array>
#include <string>

#include "inklearn/core/errors.hpp"
#include "inklearn/curved_em/curved_em.hpp"

namespace inklearn::curved {

namespace {
constexpr double kMaxSeed = 9007199254740992.0;  // 2^53: exact in JSON
}  // namespace

const ParamSpec kEmParams[21] = {
    {"components", ParamType::kInteger, "\"auto\"", 1, 1000, nullptr, true,
     "number of components K, or \"auto\": the lowest BIC over components_min..components_max"},
    {"components_min", ParamType::kInteger, "1", 1, 1000, nullptr, false, "smallest K tried by components \"auto\""},
    {"components_max", ParamType::kInteger, "20", 1, 1000, nullptr, false, "largest K tried by components \"auto\""},
    {"max_iter", ParamType::kInteger, "300", 1, 100000, nullptr, false, "maximum EM iterations per run"},
    {"tol", ParamType::kNumber, "1e-6", 0, 1, nullptr, false,
     "EM stops when the relative log-likelihood change falls below this"},
    {"seed", ParamType::kInteger, "0", 0, kMaxSeed, nullptr, false,
     "random seed of the initialisation; 0 = the run seed"},
    {"reg_covar", ParamType::kNumber, "1e-6", 0, 1e6, nullptr, false,
     "added to every covariance diagonal and to sigma1, sigma2 (px^2)"},
    {"init", ParamType::kEnum, "\"kmeans++\"", 0, 0, "kmeans++|chunks|fcm", false,
     "initial partition: k-means++ (best SSE of kmeans_restarts), equal chunks along the principal axis, or fuzzy "
     "C-means"},
    {"n_init", ParamType::kInteger, "10", 1, 1000, nullptr, false,
     "k-means++ restarts of init kmeans++; the partition with the lowest SSE starts EM"},
    {"projection", ParamType::kEnum, "\"minima\"", 0, 0, "minima|all_roots|nearest", false,
     "which roots of the projection cubic count: distance minima (1-2), every real root (1 or 3), or the nearest"},
    {"lsfm_assignment", ParamType::kEnum, "\"soft\"", 0, 0, "soft|hard", false,
     "weights of PCA and parabola fit: posteriors, or the paper's hard argmax classes"},
    {"root_weights", ParamType::kEnum, "\"joint\"", 0, 0, "joint|per_coordinate", false,
     "root weights of the variance update: joint term, or the paper's per-coordinate densities"},
    {"curvature_test", ParamType::kEnum, "\"scale_free\"", 0, 0, "scale_free|absolute", false,
     "degenerate rule: |c| 2 sqrt(lambda_major) >= kappa_min, or |c| >= epsilon"},
    {"kappa_min", ParamType::kNumber, "0.05", 0, 100, nullptr, false,
     "scale-free curvature threshold (sagitta / half-length over +-1 sigma); larger keeps more components straight"},
    {"epsilon", ParamType::kNumber, "1e-3", 0, 100, nullptr, false,
     "absolute curvature threshold (1/px) of curvature_test absolute"},
    {"hysteresis", ParamType::kInteger, "2", 1, 100, nullptr, false,
     "consecutive M-steps the curvature test must disagree before a component changes type"},
    {"sigma_min2", ParamType::kNumber, "0.25", 1e-12, 1e6, nullptr, false,
     "floor of sigma1, sigma2 and of linear eigenvalues (px^2)"},
    {"empty_components", ParamType::kEnum, "\"reseed\"", 0, 0, "reseed|drop", false,
     "a component with weight mass < 3 or alpha < 1e-4 is re-seeded at the worst-explained sample, or dropped"},
    {"patience", ParamType::kInteger, "5", 1, 1000, nullptr, false,
     "stop after this many consecutive log-likelihood decreases (the best parameters are returned)"},
    {"prune_log", ParamType::kNumber, "20", 5, 745, nullptr, false,
     "skip a curved term whose upper bound lies this many nats below the sample's best term"},
    {"m_step_guard", ParamType::kEnum, "\"off\"", 0, 0, "off|on", false,
     "generalised-EM safeguard: a curved component keeps its previous frame and parabola (sigma1, sigma2 "
     "re-estimated) when the M-step's new ones give a lower weighted log-density"},
};

const ParamSpec kFuzzyParams[7] = {
    {"fuzzy_m", ParamType::kNumber, "1.5", 1.0001, 10, nullptr, false,
     "degree of fuzziness m (> 1); smaller is harder, m = 2 gives the EM posterior as membership"},
    {"fuzzy_exponent", ParamType::kEnum, "\"inverse\"", 0, 0, "inverse|double_inverse", false,
     "membership exponent on the dissimilarity: 1/(m-1), or 2/(m-1)"},
    {"fuzzy_dissimilarity", ParamType::kEnum, "\"probability\"", 0, 0, "probability|neg_log|distance", false,
     "d = 1/(alpha p), d = -log(alpha p), or the squared axis Mahalanobis distance"},
    {"fuzzy_schedule", ParamType::kEnum, "\"until_tol\"", 0, 0, "until_tol|fixed|only", false,
     "fuzzy phase until the relative logL change < fuzzy_switch_tol, or for fuzzy_iterations, then EM; or only fuzzy "
     "to tol"},
    {"fuzzy_switch_tol", ParamType::kNumber, "1e-3", 0, 1, nullptr, false,
     "relative logL change that ends the fuzzy phase"},
    {"fuzzy_iterations", ParamType::kInteger, "10", 0, 100000, nullptr, false,
     "length of the fuzzy phase of schedule fixed"},
    {"fuzzy_mixing", ParamType::kEnum, "\"powered\"", 0, 0, "powered|plain", false,
     "fuzzy-phase mixing weights from sum u^m, or from sum u"},
};

namespace {

template <class E, std::size_t N>
E choose(const Params& p, const char* name, const std::array<const char*, N>& names) {
  const std::string v = p.string(name);
  for (std::size_t i = 0; i < N; ++i)
    if (v == names[i]) return static_cast<E>(i);
  throw ConfigError(std::string("parameter '") + name + "': unknown value '" + v + "'");
}

}  // namespace

Options options_from_params(const Params& p, bool fuzzy, std::uint64_t run_seed) {
  Options o;
  if (!p.is_auto("components")) o.components = static_cast<int>(p.integer("components"));
  o.max_iter = static_cast<int>(p.integer("max_iter"));
  o.tol = p.number("tol");
  const auto seed = static_cast<std::uint64_t>(p.integer("seed"));
  o.seed = seed == 0 ? run_seed : seed;
  o.reg_covar = p.number("reg_covar");
  o.init = choose<Init>(p, "init", std::array{"kmeans++", "chunks", "fcm"});
  o.kmeans_restarts = static_cast<int>(p.integer("n_init"));
  o.projection = choose<curve::ProjectionRule>(p, "projection", std::array{"minima", "all_roots", "nearest"});
  o.lsfm_assignment = choose<LsfmAssignment>(p, "lsfm_assignment", std::array{"soft", "hard"});
  o.root_weights = choose<RootWeights>(p, "root_weights", std::array{"joint", "per_coordinate"});
  o.curvature_test = choose<CurvatureTest>(p, "curvature_test", std::array{"scale_free", "absolute"});
  o.kappa_min = p.number("kappa_min");
  o.epsilon = p.number("epsilon");
  o.hysteresis = static_cast<int>(p.integer("hysteresis"));
  o.sigma_min2 = p.number("sigma_min2");
  o.empty_policy = choose<EmptyPolicy>(p, "empty_components", std::array{"reseed", "drop"});
  o.patience = static_cast<int>(p.integer("patience"));
  o.prune_log = p.number("prune_log");
  o.m_step_guard = p.string("m_step_guard") == "on";
  if (fuzzy) {
    FuzzyOptions& f = o.fuzzy;
    f.enabled = true;
    f.m = p.number("fuzzy_m");
    f.exponent = choose<FuzzyExponent>(p, "fuzzy_exponent", std::array{"inverse", "double_inverse"});
    f.dissimilarity = choose<Dissimilarity>(p, "fuzzy_dissimilarity", std::array{"probability", "neg_log", "distance"});
    f.schedule = choose<FuzzySchedule>(p, "fuzzy_schedule", std::array{"until_tol", "fixed", "only"});
    f.switch_tol = p.number("fuzzy_switch_tol");
    f.iterations = static_cast<int>(p.integer("fuzzy_iterations"));
    f.mixing = choose<FuzzyMixing>(p, "fuzzy_mixing", std::array{"powered", "plain"});
  }
  if (p.integer("components_min") > p.integer("components_max"))
    throw ConfigError("parameter 'components_min' (" + std::to_string(p.integer("components_min")) +
                      ") must not exceed 'components_max' (" + std::to_string(p.integer("components_max")) + ")");
  return o;
}

}  // namespace inklearn::curved
