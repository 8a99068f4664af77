// Plugin "acagmm": active-curve-axis Gaussian mixture (method.md §2.1-2.5, 2.7) on 2-D samples.
// A thin adapter: the parameter table and the EM engine are core's (inklearn/curved_em/curved_em.hpp).
#include "inklearn/core/kinds/mixture_model.hpp"
#include "inklearn/curved_em/curved_em.hpp"

namespace {

using namespace inklearn;

const auto kParams = curved::join_params(curved::kEmParams);

class AcaGmm final : public MixtureModel {
 public:
  explicit AcaGmm(const Params& p) : params_(p) { curved::options_from_params(p, false, 1); }

 protected:
  FitResult do_fit(const Eigen::Ref<const Eigen::MatrixXd>& samples, const RunContext& ctx) override {
    return curved::to_fit_result(curved::fit_with_params(samples, params_, false, ctx.seed));
  }

 private:
  Params params_;
};

Plugin* create(const Params& p) { return new AcaGmm(p); }

const PluginDescriptor kDescriptor{kAbiVersion,
                                   PluginKind::kMixtureModel,
                                   "acagmm",
                                   "0.1.0",
                                   "active-curve-axis GMM: linear and parabola-axis components, EM (2-D samples)",
                                   INKLEARN_BUILD_ID,
                                   kParams.data(),
                                   kParams.size(),
                                   &create};

}  // namespace

INKLEARN_PLUGIN(kDescriptor)
