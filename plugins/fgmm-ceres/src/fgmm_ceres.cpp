// Plugin "fgmm-ceres": fgmm, then a Ceres refinement of every curved component's axis (robust
// orthogonal distances of its weighted samples), then Sigma1, Sigma2 re-estimated on the refined
// axis and a final E-step. A refined component is kept only when it lowers neither the
// log-likelihood nor raises the mean orthogonal residual (mean L2) of the fgmm result, so the
// plugin never ends worse than fgmm on either measure.
#include <chrono>

#include "inklearn/core/kinds/mixture_model.hpp"
#include "inklearn/curved_em/curved_em.hpp"
#include "refine.hpp"

namespace {

using namespace inklearn;

const ParamSpec kCeresParams[] = {
    {"loss", ParamType::kEnum, "\"huber\"", 0, 0, "huber|cauchy", false,
     "robust loss of the orthogonal distances in the axis refinement"},
    {"loss_scale", ParamType::kNumber, "1.0", 1e-6, 1e6, nullptr, false,
     "scale of the robust loss (px): distances beyond it are down-weighted"},
    {"ceres_max_iterations", ParamType::kInteger, "50", 1, 10000, nullptr, false,
     "Levenberg-Marquardt iterations per component"},
    {"refine_min_weight", ParamType::kNumber, "1e-3", 0, 1, nullptr, false,
     "samples with a posterior below this take no part in a component's refinement"},
    {"refine_max_kappa", ParamType::kNumber, "1.0", 0, 100, nullptr, false,
     "bound on the refined |c| 2 sqrt(sigma1) (sagitta / half-length of the arc over +-1 sigma)"},
};

const auto kParams = curved::join_params(curved::kEmParams, curved::kFuzzyParams, kCeresParams);

/// The two measures the refinement must not worsen.
struct Score {
  double log_likelihood = 0.0;
  double mean_residual = 0.0;  ///< mean over samples of L2 (distance to the argmax axis)
  AxisCoordinates axes;
};

Score score(const Mixture& m, const Eigen::Ref<const Eigen::MatrixXd>& X, curve::ProjectionRule rule) {
  Score s;
  s.log_likelihood = curved::log_likelihood(m, X, rule);
  s.axes = curved::axis_coordinates(m, X, rule);
  s.mean_residual = s.axes.l2.mean();
  return s;
}

class FgmmCeres final : public MixtureModel {
 public:
  explicit FgmmCeres(const Params& p) : params_(p) {
    curved::options_from_params(p, true, 1);
    refine_.loss = p.string("loss") == "cauchy" ? fgmm_ceres::Loss::kCauchy : fgmm_ceres::Loss::kHuber;
    refine_.loss_scale = p.number("loss_scale");
    refine_.max_iterations = static_cast<int>(p.integer("ceres_max_iterations"));
    refine_.max_kappa = p.number("refine_max_kappa");
    min_weight_ = p.number("refine_min_weight");
  }

 protected:
  FitResult do_fit(const Eigen::Ref<const Eigen::MatrixXd>& samples, const RunContext& ctx) override {
    curved::PluginFit fit = curved::fit_with_params(samples, params_, true, ctx.seed);
    const curved::Options o = curved::options_from_params(params_, true, ctx.seed);
    const auto t0 = std::chrono::steady_clock::now();
    Mixture best = fit.result.mixture;
    Score best_score = score(best, samples, o.projection);
    const Score fgmm_score = best_score;
    const Eigen::MatrixXd post = best.responsibilities(samples);
    int refined = 0;
    for (int i = 0; i < best.size(); ++i) {
      if (best[i].type != AxisType::kCurved) continue;
      const Eigen::VectorXd w = (post.col(i).array() >= min_weight_).select(post.col(i), 0.0);
      Component k = fgmm_ceres::refine_axis(best[i], samples, w, refine_);
      const curved::AxisVariances v = curved::axis_second_moments(samples, post.col(i), k, k.sigma1, k.sigma2,
                                                                  o.projection, o.root_weights, o.sigma_min2);
      k.sigma1 = v.sigma1 + o.reg_covar;
      k.sigma2 = v.sigma2 + o.reg_covar;
      curved::complete_curved(k);
      Mixture candidate = best;
      candidate.components()[static_cast<std::size_t>(i)] = k;
      const Score s = score(candidate, samples, o.projection);
      if (s.log_likelihood >= best_score.log_likelihood && s.mean_residual <= best_score.mean_residual) {
        best = std::move(candidate);
        best_score = s;
        ++refined;
      }
    }
    FitResult out = curved::to_fit_result(std::move(fit));
    out.mixture = std::move(best);
    out.axes = std::move(best_score.axes);
    out.details["refined_components"] = refined;
    out.details["fgmm_log_likelihood"] = fgmm_score.log_likelihood;
    out.details["fgmm_mean_residual"] = fgmm_score.mean_residual;
    out.details["log_likelihood"] = best_score.log_likelihood;
    out.details["mean_residual"] = best_score.mean_residual;
    out.details["refine_seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return out;
  }

 private:
  Params params_;
  fgmm_ceres::RefineOptions refine_;
  double min_weight_ = 1e-3;
};

Plugin* create(const Params& p) { return new FgmmCeres(p); }

const PluginDescriptor kDescriptor{kAbiVersion,
                                   PluginKind::kMixtureModel,
                                   "fgmm-ceres",
                                   "0.1.0",
                                   "fgmm with a robust Ceres refinement of each curved axis (never worse than fgmm)",
                                   INKLEARN_BUILD_ID,
                                   kParams.data(),
                                   kParams.size(),
                                   &create};

}  // namespace

INKLEARN_PLUGIN(kDescriptor)
