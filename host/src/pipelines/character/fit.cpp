// The 2-D mixture of one stroke and how many components it gets (config "character.components").
#include <algorithm>
#include <cmath>
#include <vector>

#include "inklearn/core/errors.hpp"
#include "pipelines/character/character.hpp"

namespace inklearn::host::character {
namespace {

double polyline_length(const Eigen::MatrixXd& p) {
  double s = 0.0;
  for (Eigen::Index i = 1; i < p.rows(); ++i) s += (p.row(i) - p.row(i - 1)).norm();
  return s;
}

// The grid step of the samples: the smallest gap between distinct sample columns (1 for every
// ink pixel, s for an extractor that subsamples on a grid of step s).
double grid_step(const Eigen::MatrixXd& samples) {
  std::vector<double> u(samples.data(), samples.data() + samples.rows());
  std::sort(u.begin(), u.end());
  double step = 0.0;
  for (std::size_t i = 1; i < u.size(); ++i)
    if (const double d = u[i] - u[i - 1]; d > 1e-9 && (step == 0.0 || d < step)) step = d;
  return step > 0.0 ? step : 1.0;
}

double rms(const Eigen::VectorXd& v) {
  return v.size() > 0 ? std::sqrt(v.squaredNorm() / static_cast<double>(v.size())) : 0.0;
}

FitResult fit_with(const Plugins& plugins, const nlohmann::json& params, const Eigen::MatrixXd& samples,
                   const RunContext& ctx) {
  const auto fit = [&] {
    auto mixture = plugins.registry->create_as<MixtureModel>(plugins.mixture.id, params, "/mixture/params");
    FitResult result = mixture->fit(samples, ctx);
    if (result.mixture.dim() != 2)
      throw AlgorithmError(mixture->label() + " returned a " + std::to_string(result.mixture.dim()) +
                           "-D mixture for 2-D ink samples");
    return result;
  };
  return plugins.fits ? plugins.fits->get(plugins.mixture.id, params, ctx.seed, samples, fit) : fit();
}

}  // namespace

void fit_stroke_mixture(StrokeResult& r, const Options& options, const Plugins& plugins, const RunContext& ctx) {
  const ComponentRule& rule = options.components;
  const Eigen::MatrixXd& x = r.stroke.samples;
  if (rule.mode == ComponentRule::Mode::kPlugin) {
    r.fit_params = plugins.mixture.params;
    r.fit = fit_with(plugins, r.fit_params, x, ctx);
    return;
  }
  // At most one component per 5 samples, so that every component keeps a few.
  const int cap = std::max(1, std::min(rule.max, static_cast<int>(x.rows() / 5)));
  const int lo = std::min(rule.min, cap);
  const double length = polyline_length(r.stroke.median);
  // The mean ink width (ink area / length) from the samples' grid step (a sort of their columns):
  // the width and residual rules need it, the length rule does not.
  double width = 0.0;
  if (rule.mode != ComponentRule::Mode::kLength) {
    const double step = grid_step(x);
    width = static_cast<double>(x.rows()) * step * step / std::max(length, 1.0);
  }
  const double per_component =
      rule.mode == ComponentRule::Mode::kLength ? rule.length_per_component : rule.widths_per_component * width;
  const int first_k = std::clamp(static_cast<int>(std::ceil(length / per_component - 1e-9)), lo, cap);
  const auto params_for = [&](int k) {
    nlohmann::json p = plugins.mixture.params;
    p["components"] = k;
    return p;
  };
  if (rule.mode != ComponentRule::Mode::kResidual) {
    r.fit_params = params_for(first_k);
    r.fit = fit_with(plugins, r.fit_params, x, ctx);
    return;
  }
  // kResidual: the smallest K in [lo, cap] whose RMS L2 is at most residual x the mean width,
  // searched from the width rule's K (down while it holds, up until it holds).
  const double target = rule.residual * width;
  std::vector<std::pair<int, FitResult>> fits;
  const auto trial = [&](int k) -> bool {
    fits.emplace_back(k, fit_with(plugins, params_for(k), x, ctx));
    const double res = rms(fits.back().second.axes.l2);
    r.component_trials.push_back({{"components", k}, {"rms_l2", res}, {"target", target}});
    return res <= target;
  };
  int best = -1;
  if (trial(first_k)) {
    best = first_k;
    for (int k = first_k - 1; k >= lo && trial(k); --k) best = k;
  } else {
    for (int k = first_k + 1; k <= cap; ++k)
      if (trial(k)) {
        best = k;
        break;
      }
    if (best < 0) best = std::max(first_k, fits.back().first);  // none reached the target: the largest K tried
  }
  for (auto& [k, fit] : fits)
    if (k == best) {
      r.fit = std::move(fit);
      break;
    }
  r.fit_params = params_for(best);
}

}  // namespace inklearn::host::character
