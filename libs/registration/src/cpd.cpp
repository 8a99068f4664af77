// Affine and control-point non-rigid coherent point drift (see cpd.hpp).
#include "inklearn/registration/cpd.hpp"

#include <cmath>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "estep.hpp"
#include "inklearn/core/errors.hpp"

namespace inklearn::registration {
namespace {

void check_inputs(const Points& x, const Points& y, const CpdOptions& o, const char* what) {
  if (x.rows() == 0 || y.rows() == 0) {
    throw DataError(std::string(what) + ": both point sets must be non-empty (got " + std::to_string(x.rows()) +
                    " data and " + std::to_string(y.rows()) + " model points)");
  }
  if (!(o.outlier_weight >= 0.0 && o.outlier_weight < 1.0) || o.max_iterations < 1 || !(o.tolerance >= 0.0)) {
    throw DataError(std::string(what) + ": outlier_weight must lie in [0, 1), max_iterations >= 1, tolerance >= 0");
  }
}

bool converged(double before, double after, double tolerance) { return std::abs(before - after) <= tolerance * before; }

// exp(-|a_i - b_j|^2 / (2 beta^2)), rows of a by rows of b.
Eigen::MatrixXd gaussian(const Points& a, const Points& b, double beta) {
  const Eigen::VectorXd asq = a.rowwise().squaredNorm();
  const Eigen::RowVectorXd bsq = b.rowwise().squaredNorm().transpose();
  Eigen::MatrixXd g = a * b.transpose();
  g.array() = (((2.0 * g.array()).colwise() - asq.array()).rowwise() - bsq.array()) / (2.0 * beta * beta);
  return g.array().min(0.0).exp().matrix();
}

}  // namespace

Points AffineMap::apply(const Points& p) const { return ((p * a.transpose()).rowwise() + t.transpose()); }

AffineMap AffineMap::then(const AffineMap& next) const { return {next.a * a, next.a * t + next.t}; }

double initial_sigma2(const Points& x, const Points& y) {
  const double m = static_cast<double>(y.rows());
  const double n = static_cast<double>(x.rows());
  const Eigen::Vector2d sx = x.colwise().sum();
  const Eigen::Vector2d sy = y.colwise().sum();
  const double total = m * x.squaredNorm() + n * y.squaredNorm() - 2.0 * sx.dot(sy);
  return total / (2.0 * m * n);
}

AffineResult affine_cpd(const Points& x, const Points& y, const CpdOptions& options, double sigma2) {
  check_inputs(x, y, options, "affine_cpd");
  AffineResult r;
  r.sigma2 = sigma2 > 0 ? sigma2 : initial_sigma2(x, y);
  detail::Estep e;
  Points ty = y;
  for (r.iterations = 1; r.iterations <= options.max_iterations; ++r.iterations) {
    e.run(x, ty, r.sigma2, options.outlier_weight);
    const Eigen::RowVector2d mux = e.pt1.transpose() * x / e.np;
    const Eigen::RowVector2d muy = e.p1.transpose() * y / e.np;
    const Points yc = y.rowwise() - muy;
    // B = (X^T P^T Yc)(Yc^T d(P1) Yc)^-1 with centred sums: px - p1 mux for P X centred.
    const Eigen::Matrix2d num = (e.px - e.p1 * mux).transpose() * yc;
    const Eigen::Matrix2d den = yc.transpose() * e.p1.asDiagonal() * yc;
    r.map.a = num * den.inverse();
    r.map.t = mux.transpose() - r.map.a * muy.transpose();
    ty = r.map.apply(y);
    const double before = r.sigma2;
    r.sigma2 = detail::update_sigma2(e, x, ty, options.sigma2_min);
    if (converged(before, r.sigma2, options.tolerance)) break;
  }
  r.iterations = std::min(r.iterations, options.max_iterations);
  return r;
}

Points GaussianField::apply(const Points& p) const { return p + gaussian(p, control, beta) * weights; }

NonrigidResult nonrigid_cpd(const Points& x, const Points& y, const Points& control, const NonrigidOptions& options,
                            double sigma2) {
  check_inputs(x, y, options.cpd, "nonrigid_cpd");
  if (control.rows() == 0 || !(options.beta > 0.0) || !(options.lambda > 0.0)) {
    throw DataError("nonrigid_cpd: needs at least one control point, beta > 0 and lambda > 0");
  }
  NonrigidResult r;
  r.field.control = control;
  r.field.beta = options.beta;
  r.field.weights = Eigen::MatrixX2d::Zero(control.rows(), 2);
  r.sigma2 = sigma2 > 0 ? sigma2 : initial_sigma2(x, y);
  // Low-rank basis: the eigenvectors of G_CC with eigenvalues above rank_tolerance of the
  // largest. W = Q A, so the regulariser is tr(A^T L A) and the M-step an r x r solve; the
  // dropped directions are the near-dependent, high-frequency ones that made the field swing
  // between the points.
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(gaussian(control, control, options.beta));
  const Eigen::VectorXd& values = eig.eigenvalues();  // ascending
  Eigen::Index first = 0;
  while (first + 1 < values.size() && values(first) < options.rank_tolerance * values.maxCoeff()) ++first;
  const Eigen::MatrixXd q = eig.eigenvectors().rightCols(values.size() - first);
  const Eigen::VectorXd lambda = values.tail(values.size() - first);
  const Eigen::MatrixXd basis = gaussian(y, control, options.beta) * q;  // M x r
  detail::Estep e;
  Points ty = y;
  Eigen::MatrixXd lhs(q.cols(), q.cols());
  Eigen::MatrixX2d a(q.cols(), 2);
  for (r.iterations = 1; r.iterations <= options.cpd.max_iterations; ++r.iterations) {
    e.run(x, ty, r.sigma2, options.cpd.outlier_weight);
    lhs.noalias() = basis.transpose() * e.p1.asDiagonal() * basis;
    lhs.diagonal() += options.lambda * r.sigma2 * lambda;
    a = lhs.ldlt().solve(basis.transpose() * (e.px - e.p1.asDiagonal() * y));
    ty = y + basis * a;
    const double before = r.sigma2;
    r.sigma2 = detail::update_sigma2(e, x, ty, options.cpd.sigma2_min);
    if (converged(before, r.sigma2, options.cpd.tolerance)) break;
  }
  r.field.weights = q * a;
  r.iterations = std::min(r.iterations, options.cpd.max_iterations);
  return r;
}

Points farthest_points(const Points& p, int count) {
  if (p.rows() <= count) return p;
  Points out(count, 2);
  Eigen::VectorXd dist = (p.rowwise() - p.row(0)).rowwise().squaredNorm();
  out.row(0) = p.row(0);
  for (int k = 1; k < count; ++k) {
    Eigen::Index far = 0;
    dist.maxCoeff(&far);
    out.row(k) = p.row(far);
    dist = dist.cwiseMin((p.rowwise() - p.row(far)).rowwise().squaredNorm());
  }
  return out;
}

}  // namespace inklearn::registration
