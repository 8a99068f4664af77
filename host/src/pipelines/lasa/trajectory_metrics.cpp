#include "inklearn/host/trajectory_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <Eigen/Cholesky>

#include "inklearn/core/errors.hpp"

namespace inklearn::host {
namespace {

std::string shape_of(const Eigen::MatrixXd& m) { return std::to_string(m.rows()) + " x " + std::to_string(m.cols()); }

}  // namespace

double rmse(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  if (a.size() == 0 || a.rows() != b.rows() || a.cols() != b.cols())
    throw DataError("rmse: trajectories must be non-empty and of equal shape (" + shape_of(a) + " vs " + shape_of(b) +
                    ")");
  return std::sqrt((a - b).rowwise().squaredNorm().mean());
}

DtwResult dtw(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  if (a.rows() == 0 || b.rows() == 0 || a.cols() != b.cols())
    throw DataError("dtw: trajectories must be non-empty with equal dimensions (" + shape_of(a) + " vs " + shape_of(b) +
                    ")");
  const Eigen::Index n = a.rows();
  const Eigen::Index m = b.rows();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // Two rows of the cost table and of the matching path lengths (ties prefer the diagonal).
  std::vector<double> prev(static_cast<std::size_t>(m + 1), kInf), cur(prev.size(), kInf);
  std::vector<int> prev_len(prev.size(), 0), cur_len(prev.size(), 0);
  prev[0] = 0.0;
  for (Eigen::Index i = 1; i <= n; ++i) {
    cur[0] = kInf;
    for (Eigen::Index j = 1; j <= m; ++j) {
      const auto uj = static_cast<std::size_t>(j);
      const double cost = (a.row(i - 1) - b.row(j - 1)).norm();
      double best = prev[uj - 1];
      int len = prev_len[uj - 1];
      if (prev[uj] < best) {
        best = prev[uj];
        len = prev_len[uj];
      }
      if (cur[uj - 1] < best) {
        best = cur[uj - 1];
        len = cur_len[uj - 1];
      }
      cur[uj] = best + cost;
      cur_len[uj] = len + 1;
    }
    std::swap(prev, cur);
    std::swap(prev_len, cur_len);
  }
  DtwResult r;
  r.distance = prev[static_cast<std::size_t>(m)];
  r.path_length = prev_len[static_cast<std::size_t>(m)];
  r.mean_cost = r.distance / r.path_length;
  return r;
}

Eigen::MatrixXd interpolate(const Eigen::VectorXd& time, const Eigen::MatrixXd& values, const Eigen::VectorXd& at) {
  if (time.size() == 0 || time.size() != values.rows())
    throw DataError("interpolate: " + std::to_string(time.size()) + " time stamps for " +
                    std::to_string(values.rows()) + " rows");
  for (Eigen::Index i = 1; i < time.size(); ++i)
    if (!(time[i] > time[i - 1]))
      throw DataError("interpolate: time must be strictly increasing (index " + std::to_string(i) + ")");
  Eigen::MatrixXd out(at.size(), values.cols());
  const double* begin = time.data();
  const double* end = time.data() + time.size();
  for (Eigen::Index q = 0; q < at.size(); ++q) {
    const double t = at[q];
    if (t <= time[0]) {
      out.row(q) = values.row(0);
      continue;
    }
    if (t >= time[time.size() - 1]) {
      out.row(q) = values.row(values.rows() - 1);
      continue;
    }
    const Eigen::Index hi = std::upper_bound(begin, end, t) - begin;  // time[hi-1] <= t < time[hi]
    const double w = (t - time[hi - 1]) / (time[hi] - time[hi - 1]);
    out.row(q) = (1.0 - w) * values.row(hi - 1) + w * values.row(hi);
  }
  return out;
}

double tube_fraction(const Eigen::MatrixXd& points, const Eigen::MatrixXd& means,
                     const std::vector<Eigen::MatrixXd>& covariances, double n_sigma) {
  if (points.rows() == 0 || points.rows() != means.rows() || points.cols() != means.cols() ||
      static_cast<Eigen::Index>(covariances.size()) != points.rows())
    throw DataError("tube_fraction: " + shape_of(points) + " points, " + shape_of(means) + " means and " +
                    std::to_string(covariances.size()) + " covariances do not match");
  Eigen::Index inside = 0;
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const Eigen::LLT<Eigen::MatrixXd> llt(covariances[static_cast<std::size_t>(i)]);
    if (llt.info() != Eigen::Success)
      throw DataError("tube_fraction: covariance " + std::to_string(i) + " is not positive definite");
    const Eigen::VectorXd d = (points.row(i) - means.row(i)).transpose();
    const double mahalanobis2 = llt.matrixL().solve(d).squaredNorm();
    if (mahalanobis2 <= n_sigma * n_sigma) ++inside;
  }
  return static_cast<double>(inside) / static_cast<double>(points.rows());
}

}  // namespace inklearn::host
