// Plugin "fgmm": fuzzy Gaussian mixture = AcaGMM plus the fuzzy C-means phase of method.md §2.6
// (memberships from a dissimilarity, M-step weights u^m, then plain EM to the EM fixed point).
// A thin adapter over core's engine (inklearn/curved_em/curved_em.hpp).
#include "inklearn/core/kinds/mixture_model.hpp"
#include "inklearn/curved_em/curved_em.hpp"

namespace {

using namespace inklearn;

const auto kParams = curved::join_params(curved::kEmParams, curved::kFuzzyParams);

class Fgmm final : public MixtureModel {
 public:
  explicit Fgmm(const Params& p) : params_(p) { curved::options_from_params(p, true, 1); }

 protected:
  FitResult do_fit(const Eigen::Ref<const Eigen::MatrixXd>& samples, const RunContext& ctx) override {
    return curved::to_fit_result(curved::fit_with_params(samples, params_, true, ctx.seed));
  }

 private:
  Params params_;
};

Plugin* create(const Params& p) { return new Fgmm(p); }

const PluginDescriptor kDescriptor{kAbiVersion,
                                   PluginKind::kMixtureModel,
                                   "fgmm",
                                   "0.1.0",
                                   "fuzzy GMM: AcaGMM components with a fuzzy C-means phase before EM (2-D samples)",
                                   INKLEARN_BUILD_ID,
                                   kParams.data(),
                                   kParams.size(),
                                   &create};

}  // namespace

INKLEARN_PLUGIN(kDescriptor)
