#include "stroke_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "inklearn/glyph/glyph.hpp"

namespace inklearn::bench {
namespace {

double mean_distance(const Eigen::MatrixXd& points, const Eigen::MatrixXd& polyline) {
  double sum = 0;
  for (Eigen::Index i = 0; i < points.rows(); ++i)
    sum += glyph::distance_to_polyline(polyline, points.row(i).transpose());
  return sum / static_cast<double>(points.rows());
}

}  // namespace

Eigen::MatrixXd densify(const Eigen::MatrixXd& polyline, double step) {
  std::vector<Eigen::RowVector2d> pts{polyline.row(0)};
  for (Eigen::Index i = 0; i + 1 < polyline.rows(); ++i) {
    const Eigen::RowVector2d a = polyline.row(i), b = polyline.row(i + 1);
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step)));
    for (int k = 1; k <= n; ++k) pts.push_back(a + (b - a) * (static_cast<double>(k) / n));
  }
  Eigen::MatrixXd out(static_cast<Eigen::Index>(pts.size()), 2);
  for (std::size_t i = 0; i < pts.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = pts[i];
  return out;
}

double chamfer(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return 0.5 * (mean_distance(densify(a), b) + mean_distance(densify(b), a));
}

std::vector<int> hungarian(const Eigen::MatrixXd& cost) {
  // Kuhn-Munkres with potentials on a square matrix padded with a cost above every entry.
  const int rows = static_cast<int>(cost.rows()), cols = static_cast<int>(cost.cols());
  const int n = std::max(rows, cols);
  const double pad = (cost.size() ? cost.maxCoeff() : 0.0) + 1.0;
  auto c = [&](int i, int j) { return i < rows && j < cols ? cost(i, j) : pad; };
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(static_cast<std::size_t>(n) + 1, 0), v(static_cast<std::size_t>(n) + 1, 0);
  std::vector<int> p(static_cast<std::size_t>(n) + 1, 0), way(static_cast<std::size_t>(n) + 1, 0);
  for (int i = 1; i <= n; ++i) {
    p[0] = i;
    int j0 = 0;
    std::vector<double> minv(static_cast<std::size_t>(n) + 1, inf);
    std::vector<char> used(static_cast<std::size_t>(n) + 1, 0);
    do {
      used[static_cast<std::size_t>(j0)] = 1;
      const int i0 = p[static_cast<std::size_t>(j0)];
      double delta = inf;
      int j1 = 0;
      for (int j = 1; j <= n; ++j) {
        if (used[static_cast<std::size_t>(j)]) continue;
        const double cur = c(i0 - 1, j - 1) - u[static_cast<std::size_t>(i0)] - v[static_cast<std::size_t>(j)];
        if (cur < minv[static_cast<std::size_t>(j)]) {
          minv[static_cast<std::size_t>(j)] = cur;
          way[static_cast<std::size_t>(j)] = j0;
        }
        if (minv[static_cast<std::size_t>(j)] < delta) {
          delta = minv[static_cast<std::size_t>(j)];
          j1 = j;
        }
      }
      for (int j = 0; j <= n; ++j) {
        if (used[static_cast<std::size_t>(j)]) {
          u[static_cast<std::size_t>(p[static_cast<std::size_t>(j)])] += delta;
          v[static_cast<std::size_t>(j)] -= delta;
        } else {
          minv[static_cast<std::size_t>(j)] -= delta;
        }
      }
      j0 = j1;
    } while (p[static_cast<std::size_t>(j0)] != 0);
    do {
      const int j1 = way[static_cast<std::size_t>(j0)];
      p[static_cast<std::size_t>(j0)] = p[static_cast<std::size_t>(j1)];
      j0 = j1;
    } while (j0 != 0);
  }
  std::vector<int> result(static_cast<std::size_t>(rows), -1);
  for (int j = 1; j <= n; ++j) {
    const int i = p[static_cast<std::size_t>(j)] - 1;
    if (i < rows && j - 1 < cols) result[static_cast<std::size_t>(i)] = j - 1;
  }
  return result;
}

StrokeComparison compare_strokes(const std::vector<Eigen::MatrixXd>& predicted,
                                 const std::vector<Eigen::MatrixXd>& truth, double match_threshold) {
  StrokeComparison r;
  r.n_pred = static_cast<int>(predicted.size());
  r.n_true = static_cast<int>(truth.size());
  if (predicted.empty() || truth.empty()) return r;
  Eigen::MatrixXd cost(r.n_pred, r.n_true);
  for (int i = 0; i < r.n_pred; ++i)
    for (int j = 0; j < r.n_true; ++j)
      cost(i, j) = chamfer(predicted[static_cast<std::size_t>(i)], truth[static_cast<std::size_t>(j)]);
  const std::vector<int> match = hungarian(cost);
  std::vector<std::pair<int, int>> good;  // (predicted, true) below the threshold
  int paired = 0;
  for (int i = 0; i < r.n_pred; ++i) {
    const int j = match[static_cast<std::size_t>(i)];
    if (j < 0) continue;
    ++paired;
    r.mean_chamfer += cost(i, j);
    if (cost(i, j) >= match_threshold) continue;
    good.emplace_back(i, j);
    const Eigen::MatrixXd& p = predicted[static_cast<std::size_t>(i)];
    const Eigen::MatrixXd& t = truth[static_cast<std::size_t>(j)];
    const Eigen::RowVector2d ps = p.row(0), pe = p.row(p.rows() - 1), ts = t.row(0), te = t.row(t.rows() - 1);
    r.direction_right += (ps - ts).norm() + (pe - te).norm() < (ps - te).norm() + (pe - ts).norm();
  }
  r.mean_chamfer /= paired;
  r.matches = static_cast<int>(good.size());
  for (std::size_t a = 0; a < good.size(); ++a)
    for (std::size_t b = a + 1; b < good.size(); ++b) {
      ++r.order_pairs;
      r.order_agree += (good[a].first < good[b].first) == (good[a].second < good[b].second);
    }
  auto stack = [](const std::vector<Eigen::MatrixXd>& lines) {
    std::vector<Eigen::MatrixXd> dense;
    Eigen::Index n = 0;
    for (const auto& l : lines) {
      dense.push_back(densify(l));
      n += dense.back().rows();
    }
    Eigen::MatrixXd all(n, 2);
    Eigen::Index at = 0;
    for (const auto& d : dense) {
      all.middleRows(at, d.rows()) = d;
      at += d.rows();
    }
    return all;
  };
  const Eigen::MatrixXd pa = stack(predicted), ta = stack(truth);
  auto nearest_mean = [](const Eigen::MatrixXd& from, const Eigen::MatrixXd& to) {
    double sum = 0;
    for (Eigen::Index i = 0; i < from.rows(); ++i)
      sum += std::sqrt((to.rowwise() - from.row(i)).rowwise().squaredNorm().minCoeff());
    return sum / static_cast<double>(from.rows());
  };
  r.glyph_chamfer = 0.5 * (nearest_mean(pa, ta) + nearest_mean(ta, pa));
  return r;
}

}  // namespace inklearn::bench
