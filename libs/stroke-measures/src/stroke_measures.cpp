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

// DTW and Frechet run over the cost matrix by anti-diagonals: the cells (i, k - i) of one
// diagonal depend only on the two diagonals before it, so each diagonal is one vectorised pass
// (its distances, then the recurrence), with three diagonals kept (no n x m matrices). Slot i + 1
// of a diagonal's buffer holds row i; slots never written for that diagonal hold the sentinel
// (cost +inf, steps 0), which the recurrence never takes, so a missing predecessor at the edge
// of the matrix needs no branch. Every cell is computed with the operations of the row-by-row
// recurrence in the same order, so the results are the same to the bit.

namespace detail {

// d[i] = |a_i - b_(k - i)| for i in [lo, hi], with br the rows of b reversed (row k - i of b is
// row shift + i of br, shift = m - 1 - k) and the columns at a + c * a_stride, br + c * br_stride;
// the squares summed in column order as (a.row(i) - b.row(j)).norm() does. Cloned by CPU (sqrt
// is exact in every clone).
INKLEARN_SIMD_CLONES
void diagonal_distances(const double* a, Eigen::Index a_stride, const double* br, Eigen::Index br_stride,
                        Eigen::Index dims, Eigen::Index shift, Eigen::Index lo, Eigen::Index hi,
                        double* __restrict d) {
  for (Eigen::Index i = lo; i <= hi; ++i) {
    const double v = br[shift + i] - a[i];
    d[i] = v * v;
  }
  for (Eigen::Index c = 1; c < dims; ++c) {
    const double* __restrict ac = a + c * a_stride;
    const double* __restrict bc = br + c * br_stride;
    for (Eigen::Index i = lo; i <= hi; ++i) {
      const double v = bc[shift + i] - ac[i];
      d[i] += v * v;
    }
  }
  for (Eigen::Index i = lo; i <= hi; ++i) d[i] = std::sqrt(d[i]);
}

// One diagonal of DTW: the predecessor of least cost among the diagonal (c2, s2), up and left
// ones (c1, s1) in that order, ties to the fewer steps, plus the cell's distance.
INKLEARN_SIMD_CLONES
void dtw_diagonal(Eigen::Index lo, Eigen::Index hi, const double* __restrict d, const double* __restrict c2,
                  const double* __restrict s2, const double* __restrict c1, const double* __restrict s1,
                  double* __restrict c0, double* __restrict s0) {
  for (Eigen::Index i = lo; i <= hi; ++i) {
    double best = c2[i], steps = s2[i];
    const double cu = c1[i], su = s1[i];
    const bool up = cu < best || (cu == best && su < steps);
    best = up ? cu : best;
    steps = up ? su : steps;
    const double cl = c1[i + 1], sl = s1[i + 1];
    const bool left = cl < best || (cl == best && sl < steps);
    best = left ? cl : best;
    steps = left ? sl : steps;
    c0[i + 1] = best + d[i];
    s0[i + 1] = steps + 1.0;
  }
}

// One diagonal of the discrete Frechet distance: max(min of the three predecessors, distance).
INKLEARN_SIMD_CLONES
void frechet_diagonal(Eigen::Index lo, Eigen::Index hi, const double* __restrict d, const double* __restrict c2,
                      const double* __restrict c1, double* __restrict c0) {
  for (Eigen::Index i = lo; i <= hi; ++i) {
    const double prev = std::min(std::min(c1[i], c2[i]), c1[i + 1]);
    c0[i + 1] = prev < d[i] ? d[i] : prev;
  }
}

}  // namespace detail

namespace {

// Runs `step(k, lo, hi, d, slot)` over the anti-diagonals k = 0 .. n + m - 2 of a against b, with
// d the diagonal's distances (indexed by row) and slot = k % 3 the buffer it writes.
template <class Step>
void over_diagonals(const Polyline& a, const Polyline& b, Step&& step) {
  const Eigen::Index n = a.rows(), m = b.rows();
  const Polyline br = b.colwise().reverse();
  std::vector<double> d(static_cast<std::size_t>(n));
  for (Eigen::Index k = 0; k <= n + m - 2; ++k) {
    const Eigen::Index lo = std::max<Eigen::Index>(0, k - m + 1), hi = std::min(n - 1, k);
    detail::diagonal_distances(a.data(), a.outerStride(), br.data(), br.outerStride(), a.cols(), m - 1 - k, lo, hi,
                               d.data());
    step(k, lo, hi, d.data(), static_cast<std::size_t>(k % 3));
  }
}

}  // namespace

double dtw_mean(const Polyline& a, const Polyline& b) {
  check_pair(a, b, "dtw");
  const Eigen::Index n = a.rows(), m = b.rows();
  const auto slots = static_cast<std::size_t>(n + 1);
  std::vector<double> cost[3], steps[3];
  for (int t = 0; t < 3; ++t) {
    cost[t].assign(slots, std::numeric_limits<double>::infinity());
    steps[t].assign(slots, 0.0);
  }
  over_diagonals(a, b, [&](Eigen::Index k, Eigen::Index lo, Eigen::Index hi, const double* d, std::size_t t) {
    if (k == 0) {
      cost[0][1] = d[0];
      steps[0][1] = 1.0;
      return;
    }
    const std::size_t t1 = (t + 2) % 3, t2 = (t + 1) % 3;  // diagonals k - 1 and k - 2
    detail::dtw_diagonal(lo, hi, d, cost[t2].data(), steps[t2].data(), cost[t1].data(), steps[t1].data(),
                         cost[t].data(), steps[t].data());
  });
  const auto last = static_cast<std::size_t>((n + m - 2) % 3);
  return cost[last][static_cast<std::size_t>(n)] / steps[last][static_cast<std::size_t>(n)];
}

double discrete_frechet(const Polyline& a, const Polyline& b) {
  check_pair(a, b, "frechet");
  const Eigen::Index n = a.rows(), m = b.rows();
  std::vector<double> ca[3];
  for (auto& c : ca) c.assign(static_cast<std::size_t>(n + 1), std::numeric_limits<double>::infinity());
  over_diagonals(a, b, [&](Eigen::Index k, Eigen::Index lo, Eigen::Index hi, const double* d, std::size_t t) {
    if (k == 0) {
      ca[0][1] = std::max(0.0, d[0]);
      return;
    }
    detail::frechet_diagonal(lo, hi, d, ca[(t + 1) % 3].data(), ca[(t + 2) % 3].data(), ca[t].data());
  });
  return ca[static_cast<std::size_t>((n + m - 2) % 3)][static_cast<std::size_t>(n)];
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
