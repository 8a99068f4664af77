#include "refine.hpp"

#include <cmath>
#include <memory>

#include <ceres/ceres.h>

#include "inklearn/curved_em/curved_em.hpp"

namespace inklearn::fgmm_ceres {
namespace {

// Parameters: p[0] = c, p[1] = theta (Q rows (cos, sin), (-sin, cos)), p[2] = t, the vertex's
// shift along the initial normal n0: V = V0 + t n0. The vertex keeps its arc-length position (the
// density's arc origin); without that anchor, orthogonal distances alone let the parabola fold
// into a needle along a thick stroke.
Eigen::Matrix2d rotation(double theta) {
  Eigen::Matrix2d Q;
  Q << std::cos(theta), std::sin(theta), -std::sin(theta), std::cos(theta);
  return Q;
}

// Signed distance to y2 = c y1^2 in the vertex frame and its unit normal at the foot.
double signed_local(double c, const Eigen::Vector2d& y, Eigen::Vector2d& normal, double& foot) {
  const curve::Projection p = curve::project(c, 0.0, y[0], y[1], curve::ProjectionRule::kNearest);
  foot = p.z[0];
  normal = Eigen::Vector2d(-2.0 * c * foot, 1.0).normalized();
  return normal.dot(y - Eigen::Vector2d(foot, c * foot * foot));
}

// One sample's residual s = n . (y - P(z)) with y = Q(theta) (x - V). By the envelope theorem the
// foot z may be held fixed when differentiating: ds/dq = n . d(y - P(z))/dq.
class OrthogonalDistance final : public ceres::SizedCostFunction<1, 3> {
 public:
  OrthogonalDistance(const Eigen::Vector2d& x, const Eigen::Vector2d& v0, const Eigen::Vector2d& n0)
      : x_(x), v0_(v0), n0_(n0) {}

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const double* p = parameters[0];
    const Eigen::Matrix2d Q = rotation(p[1]);
    const Eigen::Vector2d d = x_ - (v0_ + p[2] * n0_);
    const Eigen::Vector2d y = Q * d;
    Eigen::Vector2d n;
    double z = 0.0;
    residuals[0] = signed_local(p[0], y, n, z);
    if (jacobians != nullptr && jacobians[0] != nullptr) {
      double* J = jacobians[0];
      J[0] = -n[1] * z * z;                        // dP/dc = (0, z^2)
      J[1] = n.dot(Eigen::Vector2d(y[1], -y[0]));  // dy/dtheta = (y2, -y1)
      J[2] = -(Q.transpose() * n).dot(n0_);        // dy/dt = -Q n0
    }
    return true;
  }

 private:
  Eigen::Vector2d x_, v0_, n0_;
};

}  // namespace

Component refine_axis(const Component& k, const Eigen::Ref<const Eigen::MatrixXd>& X,
                      const Eigen::Ref<const Eigen::VectorXd>& w, const RefineOptions& options) {
  const Eigen::Vector2d vertex = k.translation + k.rotation.transpose() * Eigen::Vector2d(0.0, k.offset);
  const Eigen::Vector2d normal = k.rotation.row(1).transpose();
  double p[3] = {k.curvature, std::atan2(k.rotation(0, 1), k.rotation(0, 0)), 0.0};
  ceres::Problem::Options po;
  po.loss_function_ownership = ceres::TAKE_OWNERSHIP;
  po.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  double total = 0.0, sx = 0.0, sy = 0.0;
  for (Eigen::Index n = 0; n < X.rows(); ++n) {
    if (!(w[n] > 0.0)) continue;
    ceres::LossFunction* robust = options.loss == Loss::kHuber
                                      ? static_cast<ceres::LossFunction*>(new ceres::HuberLoss(options.loss_scale))
                                      : new ceres::CauchyLoss(options.loss_scale);
    problem.AddResidualBlock(new OrthogonalDistance(X.row(n).transpose(), vertex, normal),
                             new ceres::ScaledLoss(robust, w[n], ceres::TAKE_OWNERSHIP), p);
    total += w[n];
    sx += w[n] * X(n, 0);
    sy += w[n] * X(n, 1);
  }
  if (problem.NumResidualBlocks() < 5) return k;
  // Keep the fitted arc's sagitta-to-half-length ratio over +-1 sigma1 at most max_kappa.
  const double c_max = options.max_kappa / (2.0 * std::sqrt(k.sigma1));
  problem.SetParameterLowerBound(p, 0, -c_max);
  problem.SetParameterUpperBound(p, 0, c_max);
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = options.max_iterations;
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  if (!summary.IsSolutionUsable()) return k;
  Component out = k;
  out.curvature = p[0];
  out.rotation = rotation(p[1]);
  const Eigen::Vector2d v = vertex + p[2] * normal;
  const Eigen::Vector2d mean(sx / total, sy / total);
  const double height = out.rotation.row(1).dot(mean - v);  // weighted mean's height over the vertex
  out.translation = v + out.rotation.transpose() * Eigen::Vector2d(0.0, height);
  out.offset = -height;
  curved::complete_curved(out);
  return out;
}

}  // namespace inklearn::fgmm_ceres
