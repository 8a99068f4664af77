// The EM loop of the curved-axis engine (method.md §2.7): initialisation, alternating E- and
// M-steps (with the fuzzy phase of FGMM first), empty components (§2.4.7), the best iterate; BIC
// selection of K; and the evaluation of a given mixture (log-likelihood, axis coordinates).
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

#include "detail.hpp"
#include "estep.hpp"
#include "inklearn/core/errors.hpp"
#include "mstep.hpp"

namespace inklearn::curved {

using namespace detail;

namespace {

class Engine {
 public:
  Engine(const Eigen::Ref<const Eigen::MatrixXd>& X, const Options& o)
      : X_(X), o_(o), estep_(o.projection, o.prune_log), mstep_(o) {}

  Result run(std::uint64_t seed) {
    Result res;
    const auto t_init = Clock::now();
    Rng rng(seed);
    const int K = o_.components;
    comps_.assign(static_cast<std::size_t>(K), Work{});
    cache_.reset(K, X_.rows());
    {
      const Eigen::MatrixXd w = initial_weights(X_, o_, rng);
      const Eigen::VectorXd mass = w.rowwise().sum();
      mstep_.run(X_, comps_, cache_, {&w, &mass, true});
      handle_empty(mass, nullptr, res);
    }
    res.init_seconds = seconds_since(t_init);
    bool fuzzy = o_.fuzzy.enabled;
    double best = kNegInf, prev = 0.0;
    int decreases = 0;
    std::vector<Work> best_comps = comps_;
    bool posteriors_of_best = false;  // post_ is the E-step of best_comps (no M-step since)
    for (int it = 0; it < o_.max_iter; ++it) {
      const auto t0 = Clock::now();
      // The log terms lw_ are the fuzzy phase's input only.
      const double L = estep_.run(X_, comps_, cache_, fuzzy ? &lw_ : nullptr, post_, logp_, active_);
      res.trace.push_back(L);
      posteriors_of_best = it == 0 || L > best;
      if (posteriors_of_best) {
        best = L;
        best_comps = comps_;
      }
      const bool have_prev = it > 0;
      const double rel = have_prev ? std::abs(L - prev) / std::max(std::abs(prev), 1e-300) : 1.0;
      const FuzzySchedule schedule = o_.fuzzy.schedule;
      if (fuzzy && schedule != FuzzySchedule::kOnly &&
          (schedule == FuzzySchedule::kUntilTol ? have_prev && rel < o_.fuzzy.switch_tol
                                                : res.fuzzy_iterations >= o_.fuzzy.iterations))
        fuzzy = false;
      if (!fuzzy || schedule == FuzzySchedule::kOnly) {
        decreases = have_prev && L < prev ? decreases + 1 : 0;
        res.converged = have_prev && rel < o_.tol;
        if (res.converged || decreases >= o_.patience || it + 1 == o_.max_iter) {
          res.iteration_seconds.push_back(seconds_since(t0));
          break;
        }
      }
      prev = L;
      if (fuzzy) {
        ++res.fuzzy_iterations;
        fuzzy_weights(o_.fuzzy, lw_, comps_, omega_, mass_);
        mstep_.run(X_, comps_, cache_, {&omega_, &mass_, false});
      } else {
        mass_ = post_.rowwise().sum();
        mstep_.run(X_, comps_, cache_, {&post_, &mass_, false, &active_});
      }
      handle_empty(mass_, &logp_, res);
      posteriors_of_best = false;
      res.iteration_seconds.push_back(seconds_since(t0));
    }
    res.iterations = static_cast<int>(res.trace.size());
    if (o_.m_step_guard) res.guard_kept = mstep_.guard_kept();
    comps_ = best_comps;
    res.log_likelihood = best;
    finish(res, posteriors_of_best);
    return res;
  }

 private:
  // Empty or collapsed components (§2.4.7): re-seed at the worst-explained samples, or drop.
  void handle_empty(const Eigen::VectorXd& mass, const Eigen::VectorXd* logp, Result& res) {
    const int K = static_cast<int>(comps_.size());
    if (K == 1) return;
    const Eigen::Index N = X_.rows();
    const double total = mass.sum();
    const double min_mass = std::min(3.0, 0.5 * static_cast<double>(N) / K);
    std::vector<int> empty;
    for (int i = 0; i < K; ++i)
      if (!(mass[i] >= min_mass) || !(mass[i] / total >= 1e-4)) empty.push_back(i);
    if (empty.empty() || static_cast<int>(empty.size()) == K) return;
    if (o_.empty_policy == EmptyPolicy::kDrop) {
      for (auto it = empty.rbegin(); it != empty.rend(); ++it) comps_.erase(comps_.begin() + *it);
      renormalise();
      cache_.reset(static_cast<int>(comps_.size()), N);
      for (Work& k : comps_) k.version = mstep_.fresh_version();
      return;
    }
    std::vector<Eigen::Index> order(static_cast<std::size_t>(N));
    std::iota(order.begin(), order.end(), Eigen::Index{0});
    if (logp != nullptr) {
      const std::size_t m = std::min(order.size(), empty.size());
      std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(m), order.end(),
                        [&](Eigen::Index a, Eigen::Index b) { return (*logp)[a] < (*logp)[b]; });
    }
    const WeightedMoments global = weighted_moments(X_, Eigen::VectorXd::Ones(N));
    const Frame f = principal_frame(global.covariance);
    for (std::size_t r = 0; r < empty.size(); ++r) {
      Work& k = comps_[static_cast<std::size_t>(empty[r])];
      const Eigen::Index n = order[r % order.size()];
      k = Work{};
      k.type = AxisType::kLinear;
      k.alpha = 1.0 / K;
      k.T = Eigen::Vector2d(X_(n, 0), X_(n, 1));
      k.Q = f.rotation;
      k.lambda_major = f.lambda_major / K;
      k.s1 = std::max(f.lambda_major / K, o_.sigma_min2) + o_.reg_covar;
      k.s2 = std::max(f.lambda_minor / K, o_.sigma_min2) + o_.reg_covar;
      k.S = f.rotation.transpose() * Eigen::Vector2d(k.s1, k.s2).asDiagonal() * f.rotation;
      ++res.reseeds;
    }
    renormalise();
  }

  void renormalise() {
    double s = 0.0;
    for (const Work& k : comps_) s += k.alpha;
    for (Work& k : comps_) {
      k.alpha /= s;
      prepare(k);
    }
  }

  // `evaluated`: post_ already holds the E-step of comps_ (the usual end: the last E-step was the
  // best), so the axes need no second evaluation.
  void finish(Result& res, bool evaluated) {
    std::vector<Component> out;
    out.reserve(comps_.size());
    for (const Work& k : comps_) out.push_back(to_component(k));
    res.mixture = Mixture(2, std::move(out));
    // Axis coordinates at the returned parameters, else one more pruned evaluation (cache entries
    // stamped with their curve versions are still exact, so it repeats the E-step's bits).
    if (!evaluated) estep_.run(X_, comps_, cache_, nullptr, post_, logp_, active_);
    res.axes = axes_from(post_);
  }

  AxisCoordinates axes_from(const Eigen::MatrixXd& post) {
    const Eigen::Index N = X_.rows();
    AxisCoordinates a;
    a.component.resize(N);
    a.l1.resize(N);
    a.l2.resize(N);
    for (Eigen::Index n = 0; n < N; ++n) {
      int i = 0;
      post.col(n).maxCoeff(&i);
      a.component[n] = i;
      const Work& k = comps_[static_cast<std::size_t>(i)];
      const Eigen::Vector2d y = k.Q * (Eigen::Vector2d(X_(n, 0), X_(n, 1)) - k.T);
      if (k.type == AxisType::kLinear) {
        a.l1[n] = y[0];
        a.l2[n] = std::abs(y[1]);
        continue;
      }
      const RootSet& g = cache_.get(i, n, k, y[0], y[1], o_.projection);
      double t[3] = {0.0, 0.0, 0.0};
      for (int j = 0; j < g.count; ++j) {
        const auto v = static_cast<std::size_t>(j);
        t[j] = -0.5 * (g.l1[v] * g.l1[v] * k.inv_s1 + g.l2[v] * g.l2[v] * k.inv_s2);
      }
      const double norm = log_sum_exp(t, g.count);
      double l1 = 0, l2 = 0;
      for (int j = 0; j < g.count; ++j) {
        const double r = std::exp(t[j] - norm);
        l1 += r * g.l1[static_cast<std::size_t>(j)];
        l2 += r * g.l2[static_cast<std::size_t>(j)];
      }
      a.l1[n] = l1;
      a.l2[n] = l2;
    }
    return a;
  }

  const Eigen::Ref<const Eigen::MatrixXd>& X_;
  const Options& o_;
  EStep estep_;
  MStep mstep_;
  ProjectionCache cache_;
  std::vector<Work> comps_;
  Eigen::MatrixXd lw_, post_, omega_;
  Eigen::VectorXd logp_, mass_;
  ActiveSets active_;
};

/// Largest coordinate magnitude accepted: squared distances and the parabola fit's sums of their
/// powers (up to the fourth, in the parabola fit) stay far from overflow below it.
constexpr double kMaxCoordinate = 1e60;

void check_input(const Eigen::Ref<const Eigen::MatrixXd>& X, const Options& o) {
  if (X.cols() != 2)
    throw DataError("curved-axis mixture: samples must be N x 2 (u, v); got " + std::to_string(X.cols()) +
                    " columns (use the gmm plugin for other dimensions)");
  if (X.rows() == 0) throw DataError("curved-axis mixture: the sample set is empty");
  if (!X.allFinite()) throw DataError("curved-axis mixture: the sample set has a non-finite value (NaN or inf)");
  Eigen::Index row = 0, col = 0;
  const double largest = X.cwiseAbs().maxCoeff(&row, &col);
  if (largest > kMaxCoordinate) {
    std::ostringstream msg;
    msg << "curved-axis mixture: sample " << row << " has a coordinate of magnitude " << largest
        << "; coordinates must lie within +-" << kMaxCoordinate
        << " (the engine squares distances and sums powers of them: rescale the data, e.g. to pixels)";
    throw DataError(msg.str());
  }
  if (o.components < 1) throw ConfigError("curved-axis mixture: components must be >= 1");
  if (o.components > X.rows())
    throw DataError("curved-axis mixture: " + std::to_string(o.components) + " components for " +
                    std::to_string(X.rows()) + " samples; components must not exceed the number of samples");
  if (o.max_iter < 1) throw ConfigError("curved-axis mixture: max_iter must be >= 1");
  if (!(o.sigma_min2 > 0.0)) throw ConfigError("curved-axis mixture: sigma_min2 must be > 0");
  if (o.fuzzy.enabled && !(o.fuzzy.m > 1.0)) throw ConfigError("curved-axis mixture: fuzzy_m must be > 1");
  if (o.kmeans_restarts < 1 || o.hysteresis < 1 || o.patience < 1)
    throw ConfigError("curved-axis mixture: kmeans_restarts, hysteresis and patience must be >= 1");
}

}  // namespace

int Result::curved_components() const {
  int n = 0;
  for (const auto& c : mixture.components()) n += c.type == AxisType::kCurved ? 1 : 0;
  return n;
}

nlohmann::json Result::details() const {
  nlohmann::json d = {{"iterations", iterations},
                      {"fuzzy_iterations", fuzzy_iterations},
                      {"em_iterations", iterations - fuzzy_iterations},
                      {"converged", converged},
                      {"log_likelihood", log_likelihood},
                      {"components", mixture.size()},
                      {"curved_components", curved_components()},
                      {"reseeds", reseeds},
                      {"init_seconds", init_seconds},
                      {"iteration_seconds", iteration_seconds}};
  if (guard_kept) d["guard_kept"] = *guard_kept;
  return d;
}

Result fit(const Eigen::Ref<const Eigen::MatrixXd>& X, const Options& options) {
  check_input(X, options);
  return Engine(X, options).run(options.seed);
}

Selection select_components(const Eigen::Ref<const Eigen::MatrixXd>& X, Options options, int k_min, int k_max) {
  if (k_min < 1 || k_min > k_max)
    throw ConfigError("components \"auto\": need 1 <= components_min <= components_max (got " + std::to_string(k_min) +
                      ", " + std::to_string(k_max) + ")");
  k_max = static_cast<int>(std::min<Eigen::Index>(k_max, X.rows()));
  k_min = std::min(k_min, k_max);
  Selection sel;
  double best_bic = std::numeric_limits<double>::infinity();
  const double log_n = std::log(static_cast<double>(X.rows()));
  for (int k = k_min; k <= k_max; ++k) {
    options.components = k;
    Result r = fit(X, options);
    const double bic = -2.0 * r.log_likelihood + r.mixture.free_parameters() * log_n;
    sel.candidates.push_back({k, bic, r.log_likelihood, r.iterations, r.curved_components()});
    if (bic < best_bic) {
      best_bic = bic;
      sel.best = std::move(r);
    }
  }
  return sel;
}

nlohmann::json Selection::details() const {
  nlohmann::json d = best.details();
  nlohmann::json rows = nlohmann::json::array();
  for (const Candidate& c : candidates)
    rows.push_back({{"components", c.components},
                    {"bic", c.bic},
                    {"log_likelihood", c.log_likelihood},
                    {"iterations", c.iterations},
                    {"curved_components", c.curved}});
  d["bic_per_k"] = rows;
  return d;
}

double log_likelihood(const Mixture& m, const Eigen::Ref<const Eigen::MatrixXd>& X, curve::ProjectionRule rule) {
  std::vector<Work> comps;
  for (const Component& c : m.components()) comps.push_back(from_component(c));
  for (Work& k : comps) k.version = 1;
  ProjectionCache cache;
  cache.reset(m.size(), X.rows());
  Eigen::MatrixXd post;
  Eigen::VectorXd logp;
  ActiveSets active;
  return EStep(rule, std::numeric_limits<double>::infinity()).run(X, comps, cache, nullptr, post, logp, active);
}

AxisCoordinates axis_coordinates(const Mixture& m, const Eigen::Ref<const Eigen::MatrixXd>& X,
                                 curve::ProjectionRule rule) {
  AxisCoordinates a = m.axis_coordinates(X);
  for (Eigen::Index n = 0; n < X.rows(); ++n) {
    const Component& k = m[a.component[n]];
    if (k.type != AxisType::kCurved) continue;
    const Eigen::Vector2d y = k.rotation * (X.row(n).transpose() - k.translation);
    const RootSet g = project_roots(k.curvature, k.offset, y[0], y[1], rule);
    double t[3] = {0.0, 0.0, 0.0};
    for (int j = 0; j < g.count; ++j) {
      const auto v = static_cast<std::size_t>(j);
      t[j] = -0.5 * (g.l1[v] * g.l1[v] / k.sigma1 + g.l2[v] * g.l2[v] / k.sigma2);
    }
    const double norm = log_sum_exp(t, g.count);
    a.l1[n] = a.l2[n] = 0.0;
    for (int j = 0; j < g.count; ++j) {
      const double r = std::exp(t[j] - norm);
      a.l1[n] += r * g.l1[static_cast<std::size_t>(j)];
      a.l2[n] += r * g.l2[static_cast<std::size_t>(j)];
    }
  }
  return a;
}

PluginFit fit_with_params(const Eigen::Ref<const Eigen::MatrixXd>& X, const Params& params, bool fuzzy,
                          std::uint64_t run_seed) {
  const Options o = options_from_params(params, fuzzy, run_seed);
  if (!params.is_auto("components")) {
    Result r = fit(X, o);
    nlohmann::json d = r.details();
    return {std::move(r), std::move(d)};
  }
  check_input(X, o);
  Selection s = select_components(X, o, static_cast<int>(params.integer("components_min")),
                                  static_cast<int>(params.integer("components_max")));
  nlohmann::json d = s.details();
  return {std::move(s.best), std::move(d)};
}

}  // namespace inklearn::curved
