// The working state of a component in the curved-axis EM engine and its conversion to and from
// the Mixture value type (method.md §2.1).
#include <cmath>

#include <Eigen/LU>

#include "detail.hpp"

namespace inklearn::curved::detail {

void prepare(Work& k) {
  const double log_alpha = k.alpha > 0.0 ? std::log(k.alpha) : kNegInf;
  if (k.type == AxisType::kCurved) {
    k.inv_s1 = 1.0 / k.s1;
    k.inv_s2 = 1.0 / k.s2;
    k.bound_s = k.s1 + k.s2;
    k.bound_shift = k.c != 0.0 ? 0.5 * k.s2 * k.inv_s1 / k.c : 0.0;
    k.log_norm = log_alpha - kLog2Pi - 0.5 * std::log(k.s1 * k.s2);
  } else {
    const double det = k.S.determinant();
    k.p00 = k.S(1, 1) / det;
    k.p11 = k.S(0, 0) / det;
    k.p01 = -0.5 * (k.S(0, 1) + k.S(1, 0)) / det;
    k.log_norm = log_alpha - kLog2Pi - 0.5 * std::log(det);
  }
}

Component to_component(const Work& k) {
  Component out;
  out.weight = k.alpha;
  out.translation = k.T;
  out.rotation = k.Q;  // for LINEAR too: the rows are the eigenvectors of S (S = Q^T diag Q + reg I)
  out.sigma1 = k.s1;
  out.sigma2 = k.s2;
  if (k.type == AxisType::kCurved) {
    out.curvature = k.c;
    out.offset = k.b;
    complete_curved(out);
  } else {
    out.type = AxisType::kLinear;
    out.mean = k.T;
    out.covariance = k.S;
  }
  return out;
}

Work from_component(const Component& c) {
  Work k;
  k.type = c.type;
  k.alpha = c.weight;
  if (c.type == AxisType::kCurved) {
    k.T = c.translation;
    k.Q = c.rotation;
    k.c = c.curvature;
    k.b = c.offset;
    k.s1 = c.sigma1;
    k.s2 = c.sigma2;
  } else {
    k.T = c.mean.head<2>();
    k.Q = c.rotation;
    k.S = c.covariance.topLeftCorner<2, 2>();
    k.s1 = c.sigma1;
    k.s2 = c.sigma2;
  }
  prepare(k);
  return k;
}

}  // namespace inklearn::curved::detail
