// Polyline measures of strokes against medians (see stroke_measures.hpp).
#include "inklearn/stroke_measures/stroke_measures.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "inklearn/core/errors.hpp"
#include "inklearn/simd/clones.hpp"

namespace inklearn::stroke_measures {
namespace {

void check_pair(const Polyline& a, const Polyline& b, const char* what) {
  if (a.rows() == 0 || b.rows() == 0) throw DataError(std::string(what) + ": a polyline is empty");
  if (a.cols() != b.cols())
    throw DataError(std::string(what) + ": polylines of " + std::to_string(a.cols()) + " and " +
                    std::to_string(b.cols()) + " columns");
}

Eigen::MatrixXd pairwise(const Polyline& a, const Polyline& b) {
  Eigen::MatrixXd d(a.rows(), b.rows());
  for (Eigen::Index i = 0; i < a.rows(); ++i)
    for (Eigen::Index j = 0; j < b.rows(); ++j) d(i, j) = (a.row(i) - b.row(j)).norm();
  return d;
}

// Hungarian method with potentials for n <= m rows/columns (1-based internally); returns the
// column of every row.
std::vector<int> assign_rows(const Eigen::MatrixXd& c) {
  const int n = static_cast<int>(c.rows()), m = static_cast<int>(c.cols());
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(n + 1, 0.0), v(m + 1, 0.0);
  std::vector<int> p(m + 1, 0), way(m + 1, 0);
  for (int i = 1; i <= n; ++i) {
    p[0] = i;
    int j0 = 0;
    std::vector<double> minv(m + 1, inf);
    std::vector<char> used(m + 1, 0);
    do {
      used[j0] = 1;
      const int i0 = p[j0];
      double delta = inf;
      int j1 = 0;
      for (int j = 1; j <= m; ++j) {
        if (used[j]) continue;
        const double cur = c(i0 - 1, j - 1) - u[i0] - v[j];
        if (cur < minv[j]) minv[j] = cur, way[j] = j0;
        if (minv[j] < delta) delta = minv[j], j1 = j;
      }
      for (int j = 0; j <= m; ++j) {
        if (used[j])
          u[p[j]] += delta, v[j] -= delta;
        else
          minv[j] -= delta;
      }
      j0 = j1;
    } while (p[j0] != 0);
    do {
      const int j1 = way[j0];
      p[j0] = p[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  std::vector<int> row_to_col(n, -1);
  for (int j = 1; j <= m; ++j)
    if (p[j] > 0) row_to_col[p[j] - 1] = j - 1;
  return row_to_col;
}

}  // namespace

double length(const Polyline& p) {
  double s = 0.0;
  for (Eigen::Index i = 1; i < p.rows(); ++i) s += (p.row(i) - p.row(i - 1)).norm();
  return s;
}

Polyline resample(const Polyline& p, double spacing) {
  if (p.rows() == 0) throw DataError("resample: the polyline is empty");
  if (p.cols() != 2) throw DataError("resample: a polyline has 2 columns, not " + std::to_string(p.cols()));
  if (!(spacing > 0.0)) throw DataError("resample: the spacing must be positive");
  const double total = length(p);
  const Eigen::Index n = std::max<Eigen::Index>(2, static_cast<Eigen::Index>(std::ceil(total / spacing - 1e-9)) + 1);
  Polyline out(n, 2);
  out.row(0) = p.row(0);
  Eigen::Index seg = 1;
  double before = 0.0;  // arc length at the start of segment seg
  for (Eigen::Index k = 1; k < n; ++k) {
    const double s = total * static_cast<double>(k) / static_cast<double>(n - 1);
    while (seg < p.rows() - 1 && before + (p.row(seg) - p.row(seg - 1)).norm() < s) {
      before += (p.row(seg) - p.row(seg - 1)).norm();
      ++seg;
    }
    if (p.rows() == 1) {
      out.row(k) = p.row(0);
      continue;
    }
    const double len = (p.row(seg) - p.row(seg - 1)).norm();
    const double f = len > 0.0 ? std::clamp((s - before) / len, 0.0, 1.0) : 1.0;
    out.row(k) = p.row(seg - 1) + f * (p.row(seg) - p.row(seg - 1));
  }
  out.row(n - 1) = p.row(p.rows() - 1);
  return out;
}

// DTW and Frechet run over the cost matrix row by row, keeping only the previous row: the
// distances of a point of a to all of b (vectorised), then the recurrence (no n x m matrices).

namespace detail {

// d[j] = |p - b_j| for the m points of b (column k at b + k * stride), the squares summed in
// column order as (a.row(i) - b.row(j)).norm() does. Cloned by CPU (sqrt is exact in every clone).
INKLEARN_SIMD_CLONES
void point_distances(const double* b, Eigen::Index m, Eigen::Index stride, Eigen::Index dims, const double* p,
                     Eigen::Index p_stride, double* __restrict d) {
  const double p0 = p[0];
  for (Eigen::Index j = 0; j < m; ++j) d[j] = (b[j] - p0) * (b[j] - p0);
  for (Eigen::Index k = 1; k < dims; ++k) {
    const double* __restrict bk = b + k * stride;
    const double pk = p[k * p_stride];
    for (Eigen::Index j = 0; j < m; ++j) d[j] += (bk[j] - pk) * (bk[j] - pk);
  }
  for (Eigen::Index j = 0; j < m; ++j) d[j] = std::sqrt(d[j]);
}

}  // namespace detail

namespace {

// d[j] = |a_i - b_j| over the points of b.
void distances(const Polyline& a, Eigen::Index i, const Polyline& b, Eigen::ArrayXd& d) {
  d.resize(b.rows());
  detail::point_distances(b.data(), b.rows(), b.outerStride(), b.cols(), a.data() + i, a.outerStride(), d.data());
}

}  // namespace

double dtw_mean(const Polyline& a, const Polyline& b) {
  check_pair(a, b, "dtw");
  const Eigen::Index n = a.rows(), m = b.rows();
  Eigen::ArrayXd d(m), cost(m), prev_cost(m);
  Eigen::ArrayXi steps(m), prev_steps(m);
  for (Eigen::Index i = 0; i < n; ++i) {
    distances(a, i, b, d);
    for (Eigen::Index j = 0; j < m; ++j) {
      if (i == 0 && j == 0) {
        cost[j] = d[j];
        steps[j] = 1;
        continue;
      }
      // Predecessor with the least cost; ties prefer the diagonal (shorter path).
      double best = std::numeric_limits<double>::infinity();
      int best_steps = 0;
      const auto consider = [&](double c, int s) {
        const bool take = c < best || (c == best && s < best_steps);
        best = take ? c : best;
        best_steps = take ? s : best_steps;
      };
      if (i > 0 && j > 0) consider(prev_cost[j - 1], prev_steps[j - 1]);
      if (i > 0) consider(prev_cost[j], prev_steps[j]);
      if (j > 0) consider(cost[j - 1], steps[j - 1]);
      cost[j] = best + d[j];
      steps[j] = best_steps + 1;
    }
    cost.swap(prev_cost);
    steps.swap(prev_steps);
  }
  return prev_cost[m - 1] / prev_steps[m - 1];
}

double discrete_frechet(const Polyline& a, const Polyline& b) {
  check_pair(a, b, "frechet");
  const Eigen::Index n = a.rows(), m = b.rows();
  Eigen::ArrayXd d(m), ca(m), prev_ca(m);
  for (Eigen::Index i = 0; i < n; ++i) {
    distances(a, i, b, d);
    for (Eigen::Index j = 0; j < m; ++j) {
      double prev;
      if (i == 0 && j == 0)
        prev = 0.0;
      else if (i == 0)
        prev = ca[j - 1];
      else if (j == 0)
        prev = prev_ca[0];
      else
        prev = std::min({prev_ca[j], prev_ca[j - 1], ca[j - 1]});
      ca[j] = std::max(prev, d[j]);
    }
    ca.swap(prev_ca);
  }
  return prev_ca[m - 1];
}

double hausdorff(const Polyline& a, const Polyline& b) {
  check_pair(a, b, "hausdorff");
  const Eigen::MatrixXd d = pairwise(a, b);
  return std::max(d.rowwise().minCoeff().maxCoeff(), d.colwise().minCoeff().maxCoeff());
}

double total_turning(const Polyline& p) {
  double turning = 0.0;
  Eigen::Vector2d prev = Eigen::Vector2d::Zero();
  bool have = false;
  for (Eigen::Index i = 1; i < p.rows(); ++i) {
    const Eigen::Vector2d seg = (p.row(i) - p.row(i - 1)).transpose();
    if (seg.norm() < 1e-9) continue;
    if (have) turning += std::abs(std::atan2(prev.x() * seg.y() - prev.y() * seg.x(), prev.dot(seg)));
    prev = seg;
    have = true;
  }
  return turning;
}

double turning_per_100px(const Polyline& p, double spacing) {
  const double total = length(p);
  if (total < spacing) return 0.0;
  return 100.0 * total_turning(resample(p, spacing)) / total;
}

bool same_direction(const Polyline& a, const Polyline& b) {
  const auto at = [](const Polyline& p, bool end) -> Eigen::Vector2d {
    return p.row(end ? p.rows() - 1 : 0).transpose();
  };
  const double kept = (at(a, false) - at(b, false)).norm() + (at(a, true) - at(b, true)).norm();
  const double crossed = (at(a, false) - at(b, true)).norm() + (at(a, true) - at(b, false)).norm();
  return kept <= crossed;
}

Polyline reversed(const Polyline& p) { return p.colwise().reverse(); }

std::vector<int> assign(const Eigen::MatrixXd& cost) {
  if (cost.rows() == 0) return {};
  if (cost.cols() == 0) return std::vector<int>(static_cast<std::size_t>(cost.rows()), -1);
  if (cost.rows() <= cost.cols()) return assign_rows(cost);
  const std::vector<int> col_to_row = assign_rows(cost.transpose());
  std::vector<int> out(static_cast<std::size_t>(cost.rows()), -1);
  for (std::size_t c = 0; c < col_to_row.size(); ++c)
    out[static_cast<std::size_t>(col_to_row[c])] = static_cast<int>(c);
  return out;
}

BoxMap BoxMap::fit(const Eigen::AlignedBox2d& from, const Eigen::AlignedBox2d& to) {
  BoxMap m;
  const Eigen::Vector2d fs = from.sizes(), ts = to.sizes();
  for (int k = 0; k < 2; ++k) m.scale[k] = fs[k] > 1e-9 ? ts[k] / fs[k] : 1.0;
  m.shift = to.center() - m.scale.cwiseProduct(from.center());
  return m;
}

Polyline BoxMap::apply(const Polyline& p) const {
  Polyline out(p.rows(), 2);
  for (Eigen::Index i = 0; i < p.rows(); ++i) out.row(i) = scale.cwiseProduct(p.row(i).transpose()) + shift;
  return out;
}

Eigen::AlignedBox2d bounds(const std::vector<Polyline>& lines) {
  Eigen::AlignedBox2d box;
  for (const auto& l : lines)
    for (Eigen::Index i = 0; i < l.rows(); ++i) box.extend(Eigen::Vector2d(l.row(i).transpose()));
  return box;
}

}  // namespace inklearn::stroke_measures
