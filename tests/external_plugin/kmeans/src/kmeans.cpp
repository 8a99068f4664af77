// Example out-of-tree plugin: hard k-means (Lloyd) as a mixture model. Each cluster becomes a
// Gaussian component with the cluster's fraction, mean and covariance (+ reg_covar): the
// classification-EM limit of a GMM. Used by docs/writing-a-plugin.md and the external-plugin test.
#include <limits>

#include <inklearn/core/errors.hpp>
#include <inklearn/core/kinds/mixture_model.hpp>
#include <inklearn/core/rng.hpp>

namespace {

class KMeans final : public inklearn::MixtureModel {
 public:
  explicit KMeans(const inklearn::Params& p)
      : k_(static_cast<int>(p.integer("components"))),
        max_iter_(static_cast<int>(p.integer("max_iter"))),
        seed_(static_cast<std::uint64_t>(p.integer("seed"))),
        reg_(p.number("reg_covar")) {}

 protected:
  inklearn::FitResult do_fit(const Eigen::Ref<const Eigen::MatrixXd>& X, const inklearn::RunContext& ctx) override {
    const Eigen::Index n = X.rows(), d = X.cols();
    if (n < k_)
      throw inklearn::DataError("kmeans: " + std::to_string(n) + " samples for " + std::to_string(k_) + " components");
    inklearn::Rng rng(seed_ != 0 ? seed_ : ctx.seed);
    Eigen::MatrixXd centres(k_, d);
    for (int k = 0; k < k_; ++k)
      centres.row(k) = X.row(static_cast<Eigen::Index>(rng.below(static_cast<std::uint64_t>(n))));
    Eigen::VectorXi label = Eigen::VectorXi::Constant(n, -1);
    inklearn::FitResult r;
    for (r.iterations = 1; r.iterations <= max_iter_; ++r.iterations) {
      bool changed = false;
      for (Eigen::Index i = 0; i < n; ++i) {
        Eigen::Index best = 0;
        (centres.rowwise() - X.row(i)).rowwise().squaredNorm().minCoeff(&best);
        changed = changed || label[i] != best;
        label[i] = static_cast<int>(best);
      }
      for (int k = 0; k < k_; ++k) {
        Eigen::RowVectorXd sum = Eigen::RowVectorXd::Zero(d);
        int count = 0;
        for (Eigen::Index i = 0; i < n; ++i)
          if (label[i] == k) {
            sum += X.row(i);
            ++count;
          }
        if (count > 0) centres.row(k) = sum / count;
      }
      if (!changed) {
        r.converged = true;
        break;
      }
    }
    r.iterations = std::min(r.iterations, max_iter_);
    std::vector<inklearn::Component> comps;
    for (int k = 0; k < k_; ++k) {
      Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(d, d);
      int count = 0;
      for (Eigen::Index i = 0; i < n; ++i)
        if (label[i] == k) {
          const Eigen::VectorXd c = (X.row(i) - centres.row(k)).transpose();
          cov += c * c.transpose();
          ++count;
        }
      if (count == 0) throw inklearn::AlgorithmError("kmeans: cluster " + std::to_string(k) + " is empty");
      Eigen::MatrixXd scaled = cov / count;
      scaled.diagonal().array() += reg_;
      comps.push_back(inklearn::Mixture::linear_component(static_cast<double>(count) / static_cast<double>(n),
                                                          centres.row(k).transpose(), scaled));
    }
    r.mixture = inklearn::Mixture(static_cast<int>(d), std::move(comps));
    r.log_likelihood_trace = {r.mixture.log_likelihood(X)};
    return r;
  }

 private:
  int k_, max_iter_;
  std::uint64_t seed_;
  double reg_;
};

const inklearn::ParamSpec kParams[] = {
    {"components", inklearn::ParamType::kInteger, "2", 1, 1000, nullptr, false, "number of clusters"},
    {"max_iter", inklearn::ParamType::kInteger, "100", 1, 100000, nullptr, false, "Lloyd iterations at most"},
    {"tol", inklearn::ParamType::kNumber, "0", 0, 1, nullptr, false,
     "unused by k-means: it stops when no label changes"},
    {"seed", inklearn::ParamType::kInteger, "0", 0, 9007199254740991.0, nullptr, false, "0 = the run's seed"},
    {"reg_covar", inklearn::ParamType::kNumber, "1e-6", 0, 1e6, nullptr, false, "added to each covariance diagonal"},
};

inklearn::Plugin* create(const inklearn::Params& p) { return new KMeans(p); }

const inklearn::PluginDescriptor kDescriptor{inklearn::kAbiVersion,
                                             inklearn::PluginKind::kMixtureModel,
                                             "kmeans",
                                             "1.0.0",
                                             "hard k-means (Lloyd) as a Gaussian mixture",
                                             INKLEARN_BUILD_ID,
                                             kParams,
                                             5,
                                             &create};

}  // namespace

INKLEARN_PLUGIN(kDescriptor)
