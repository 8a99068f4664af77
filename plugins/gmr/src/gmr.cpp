// Plugin "gmr" (kind regressor): Gaussian mixture regression, method.md §4.1 / paper Eqs. 20-24.
//
// Conditions a mixture of LINEAR Gaussian components on any subset I of its dimensions and
// predicts the others O. For a query x (|I| values) and component i with mean (mu_I, mu_O) and
// covariance blocks S_II, S_OI, S_OO:
//   h_i(x)   = w_i N(x; mu_I, S_II + reg) / sum_k w_k N(x; mu_I,k, S_II,k + reg)   (log domain)
//   eta_i(x) = mu_O + S_OI (S_II + reg)^-1 (x - mu_I)
//   C_i      = S_OO - S_OI (S_II + reg)^-1 S_IO
//   mean     = sum_i h_i eta_i
//   cov      = sum_i h_i (C_i + (eta_i - mean)(eta_i - mean)^T)   ("total", law of total variance)
//            | sum_i h_i^2 C_i                                    ("calinon-h2")
//
// Vectorised over queries: per component, once per call, the Cholesky factor L of S_II + reg,
// B = S_OI L^-T and C_i = S_OO - B B^T; then the whitened inputs Z = (X - mu_I) L^-T give the
// log-densities and eta = mu_O + Z B^T for all Q queries at once. All per-query arrays are stored
// query-major (Q rows), so every inner loop runs over contiguous memory.
#include <cmath>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "inklearn/core/errors.hpp"
#include "inklearn/core/kinds/regressor.hpp"
#include "inklearn/core/mixture.hpp"
#include "inklearn/core/params.hpp"
#include "inklearn/core/plugin.hpp"

namespace {

using inklearn::ParamSpec;
using inklearn::ParamType;

constexpr double kLog2Pi = 1.8378770664093454836;

constexpr ParamSpec kParams[] = {
    {"covariance", ParamType::kEnum, "\"total\"", 0, 0, "total|calinon-h2", false,
     "Predicted covariance: 'total' is the law of total variance (mixture of the conditionals plus "
     "the spread of their means, method.md §4.1); 'calinon-h2' is Calinon's sum of h_i^2 times each "
     "conditional covariance."},
    {"reg", ParamType::kNumber, "1e-6", 0, 1e12, nullptr, false,
     "Absolute value added to the diagonal of each component's input block before conditioning, in "
     "squared input units; guards singular input blocks (the image pipeline, with t in pixels of arc "
     "length, uses 1e-2 per method.md §10; keep it well below the input variances)."},
    {"min_weight", ParamType::kNumber, "0", 0, 1, nullptr, false,
     "Responsibilities below min_weight times the query's largest responsibility are set to zero "
     "before renormalising (0 keeps the exact mixture; e.g. 1e-8 drops negligible components)."},
};

/// Per-component quantities that do not depend on the query.
struct Conditioner {
  Eigen::LLT<Eigen::MatrixXd> chol;  ///< of S_II + reg * I
  Eigen::MatrixXd b;                 ///< |O| x |I|: S_OI L^-T
  Eigen::VectorXd mu_in;             ///< mu_I
  Eigen::RowVectorXd mu_out;         ///< mu_O^T
  double log_norm = 0.0;             ///< log w - |I|/2 log 2pi - log det L
};

class Gmr final : public inklearn::Regressor {
 public:
  explicit Gmr(const inklearn::Params& p)
      : calinon_(p.string("covariance") == "calinon-h2"), reg_(p.number("reg")), min_weight_(p.number("min_weight")) {}

 protected:
  inklearn::RegressionResult do_predict(const inklearn::RegressionQuery& q) const override {
    const inklearn::Mixture& model = *q.model;
    check_model(model);
    const Eigen::Index n_in = static_cast<Eigen::Index>(q.input_dims.size());
    const Eigen::Index n_out = static_cast<Eigen::Index>(q.output_dims.size());
    const Eigen::Index n_q = q.inputs.rows();
    const int n_k = model.size();

    // Per component: Cholesky, regression matrix B and conditional covariance (vectorised into
    // column k of `cond`, column-major |O| x |O|).
    std::vector<Conditioner> comp(static_cast<std::size_t>(n_k));
    Eigen::MatrixXd cond(n_out * n_out, n_k);
    for (int k = 0; k < n_k; ++k) {
      const inklearn::Component& c = model[k];
      Conditioner& cc = comp[static_cast<std::size_t>(k)];
      Eigen::MatrixXd s_in = c.covariance(q.input_dims, q.input_dims);
      s_in.diagonal().array() += reg_;
      cc.chol.compute(s_in);
      if (cc.chol.info() != Eigen::Success)
        throw inklearn::AlgorithmError("gmr: the input block of component " + std::to_string(k) +
                                       " is not positive definite even with reg = " + std::to_string(reg_) +
                                       "; increase the 'reg' parameter");
      cc.b = cc.chol.matrixL().solve(c.covariance(q.input_dims, q.output_dims)).transpose();
      Eigen::Map<Eigen::MatrixXd>(cond.col(k).data(), n_out, n_out) =
          c.covariance(q.output_dims, q.output_dims) - cc.b * cc.b.transpose();
      cc.mu_in = c.mean(q.input_dims);
      cc.mu_out = c.mean(q.output_dims).transpose();
      cc.log_norm = std::log(c.weight) - 0.5 * static_cast<double>(n_in) * kLog2Pi -
                    cc.chol.matrixLLT().diagonal().array().log().sum();
    }

    // One pass over the queries per component: log-densities (Q x K) and the conditional means
    // (Q x |O| per component, side by side in `eta`).
    Eigen::MatrixXd log_p(n_q, n_k);
    Eigen::MatrixXd eta(n_q, n_out * n_k);
    Eigen::MatrixXd z(n_q, n_in);
    for (int k = 0; k < n_k; ++k) {
      const Conditioner& cc = comp[static_cast<std::size_t>(k)];
      z = q.inputs.rowwise() - cc.mu_in.transpose();
      cc.chol.matrixU().solveInPlace<Eigen::OnTheRight>(z);  // z := (x - mu_I) L^-T
      log_p.col(k) = cc.log_norm - 0.5 * z.rowwise().squaredNorm().array();
      eta.middleCols(k * n_out, n_out).noalias() = z * cc.b.transpose();
      eta.middleCols(k * n_out, n_out).rowwise() += cc.mu_out;
    }

    // Responsibilities: softmax over components per query, with the optional relative floor.
    const Eigen::VectorXd top = log_p.rowwise().maxCoeff();
    Eigen::ArrayXXd h = (log_p.colwise() - top).array();
    if (min_weight_ > 0.0) h = (h < std::log(min_weight_)).select(-std::numeric_limits<double>::infinity(), h);
    h = h.exp();
    h.colwise() /= h.rowwise().sum();

    inklearn::RegressionResult result;
    result.mean = Eigen::MatrixXd::Zero(n_q, n_out);
    for (int k = 0; k < n_k; ++k) result.mean.array() += eta.middleCols(k * n_out, n_out).array().colwise() * h.col(k);

    // Covariances, one row per query (column-major |O| x |O| flattened).
    Eigen::MatrixXd cov(n_q, n_out * n_out);
    if (calinon_) {
      cov.noalias() = h.square().matrix() * cond.transpose();
    } else {
      cov.noalias() = h.matrix() * cond.transpose();
      for (int k = 0; k < n_k; ++k) {
        const Eigen::ArrayXXd dev = eta.middleCols(k * n_out, n_out).array() - result.mean.array();
        for (Eigen::Index a = 0; a < n_out; ++a)
          for (Eigen::Index b = 0; b <= a; ++b) cov.col(a + b * n_out).array() += h.col(k) * dev.col(a) * dev.col(b);
      }
    }
    result.covariance.resize(static_cast<std::size_t>(n_q));
    for (Eigen::Index i = 0; i < n_q; ++i) {
      Eigen::MatrixXd& s = result.covariance[static_cast<std::size_t>(i)];
      s.resize(n_out, n_out);
      for (Eigen::Index b = 0; b < n_out; ++b)
        for (Eigen::Index a = b; a < n_out; ++a) s(a, b) = s(b, a) = cov(i, a + b * n_out);
    }
    return result;
  }

 private:
  /// The model must be a valid mixture of LINEAR components.
  static void check_model(const inklearn::Mixture& model) {
    try {
      model.validate();
    } catch (const inklearn::AlgorithmError& e) {
      throw inklearn::DataError(std::string("gmr: the model is not a valid mixture: ") + e.what());
    }
    for (int k = 0; k < model.size(); ++k)
      if (model[k].type != inklearn::AxisType::kLinear)
        throw inklearn::ConfigError("gmr: component " + std::to_string(k) + " of " + std::to_string(model.size()) +
                                    " is CURVED (active curve axis); gmr conditions LINEAR Gaussian components "
                                    "only: use a curved-axis regressor for this model, or fit it with a plain GMM");
  }

  bool calinon_;
  double reg_;
  double min_weight_;
};

inklearn::Plugin* create(const inklearn::Params& params) { return new Gmr(params); }

const inklearn::PluginDescriptor kDescriptor{
    inklearn::kAbiVersion,
    inklearn::PluginKind::kRegressor,
    "gmr",
    "1.0.0",
    "Gaussian mixture regression: conditions a linear GMM on any subset of dimensions (mean and covariance per query)",
    INKLEARN_BUILD_ID,
    kParams,
    std::size(kParams),
    &create,
};

}  // namespace

INKLEARN_PLUGIN(kDescriptor)
