// The fuzzy C-means phase of FGMM (method.md §2.6): memberships from the E-step's log terms.
#include <algorithm>
#include <cmath>

#include "detail.hpp"

namespace inklearn::curved::detail {

void fuzzy_weights(const FuzzyOptions& f, const Eigen::MatrixXd& lw, const std::vector<Work>& comps,
                   Eigen::MatrixXd& omega, Eigen::VectorXd& mixing) {
  const Eigen::Index K = lw.rows(), N = lw.cols();
  const double e = (f.exponent == FuzzyExponent::kInverse ? 1.0 : 2.0) / (f.m - 1.0);
  omega.resize(K, N);
  mixing.setZero(K);
  for (Eigen::Index n = 0; n < N; ++n) {
    // log of the unnormalised membership: -e log d_in
    double top = kNegInf;
    for (Eigen::Index i = 0; i < K; ++i) {
      double v = kNegInf;
      if (lw(i, n) > kNegInf) {
        switch (f.dissimilarity) {
          case Dissimilarity::kProbability:
            v = e * lw(i, n);
            break;
          case Dissimilarity::kNegLog:
            v = -e * std::log(std::max(-lw(i, n), 1e-300));
            break;
          case Dissimilarity::kDistance: {
            const double d = -2.0 * (lw(i, n) - comps[static_cast<std::size_t>(i)].log_norm);
            v = -e * std::log(std::max(d, 1e-12));
            break;
          }
        }
      }
      omega(i, n) = v;
      top = std::max(top, v);
    }
    double s = 0.0;
    for (Eigen::Index i = 0; i < K; ++i) s += std::exp(omega(i, n) - top);
    const double log_s = top + std::log(s);
    for (Eigen::Index i = 0; i < K; ++i) {
      const double log_u = omega(i, n) - log_s;  // u^m = exp(m log u): no pow
      const double um = std::exp(f.m * log_u);
      omega(i, n) = um;
      mixing[i] += f.mixing == FuzzyMixing::kPowered ? um : std::exp(log_u);
    }
  }
}

}  // namespace inklearn::curved::detail
