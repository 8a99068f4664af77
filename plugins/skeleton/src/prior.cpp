/// \file prior.cpp
/// Order and direction of skeleton strokes from the prior's medians (see prior.hpp).
#include "prior.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "inklearn/glyph/glyph.hpp"
#include "inklearn/stroke_measures/stroke_measures.hpp"

namespace inklearn::skeleton {
namespace {

namespace sm = stroke_measures;
constexpr double kSpacing = 2.0;  ///< px between resampled points for the DTW costs

sm::Polyline polyline(const std::vector<cv::Point>& chain) {
  sm::Polyline p(static_cast<Eigen::Index>(std::max<std::size_t>(chain.size(), 1)), 2);
  for (std::size_t i = 0; i < chain.size(); ++i) p.row(static_cast<Eigen::Index>(i)) << chain[i].x, chain[i].y;
  return p;
}

sm::Polyline polyline(const std::vector<cv::Point2d>& median) {
  sm::Polyline p(static_cast<Eigen::Index>(median.size()), 2);
  for (std::size_t i = 0; i < median.size(); ++i) p.row(static_cast<Eigen::Index>(i)) << median[i].x, median[i].y;
  return p;
}

// Arc length along `m` of the point of `m` nearest to `p`, and that distance.
std::pair<double, double> project(const sm::Polyline& m, const Eigen::Vector2d& p) {
  double best = std::numeric_limits<double>::infinity(), at = 0.0, before = 0.0;
  for (Eigen::Index i = 1; i < m.rows(); ++i) {
    const Eigen::Vector2d a = m.row(i - 1).transpose(), b = m.row(i).transpose();
    const double len = (b - a).norm();
    const double f = len > 0.0 ? std::clamp((p - a).dot(b - a) / (len * len), 0.0, 1.0) : 0.0;
    const double d = (a + f * (b - a) - p).norm();
    if (d < best) best = d, at = before + f * len;
    before += len;
  }
  return {at, best};
}

// Mean distance from the chain's points to the median (one-sided: a piece of a stroke is close).
double piece_distance(const sm::Polyline& chain, const sm::Polyline& m) {
  double s = 0.0;
  for (Eigen::Index i = 0; i < chain.rows(); ++i) s += project(m, chain.row(i).transpose()).second;
  return s / static_cast<double>(chain.rows());
}

// Where the chain starts and ends along the median (arc length).
std::pair<double, double> span_along(const sm::Polyline& chain, const sm::Polyline& m) {
  return {project(m, chain.row(0).transpose()).first, project(m, chain.row(chain.rows() - 1).transpose()).first};
}

double end_gap(const std::vector<cv::Point>& a, const std::vector<cv::Point>& b) {
  double g = std::numeric_limits<double>::infinity();
  for (const cv::Point& p : {a.front(), a.back()})
    for (const cv::Point& q : {b.front(), b.back()}) g = std::min(g, std::hypot(p.x - q.x, p.y - q.y));
  return g;
}

}  // namespace

std::vector<std::vector<cv::Point2d>> fit_prior_medians(const nlohmann::json& stroke_data, const cv::Mat& ink,
                                                        const std::string& source) {
  const glyph::PixelGlyph g =
      glyph::to_pixels(glyph::parse_glyph(stroke_data, source + " (stroke data)"), ink.cols, ink.rows);
  Eigen::AlignedBox2d outlines, ink_box;
  for (const auto& o : g.outlines) outlines.extend(o.bounds);
  outlines.translate(Eigen::Vector2d(-0.5, -0.5));  // image frame -> sample frame
  for (int y = 0; y < ink.rows; ++y)
    for (int x = 0; x < ink.cols; ++x)
      if (ink.at<uchar>(y, x)) ink_box.extend(Eigen::Vector2d(x, y));
  const sm::BoxMap map = sm::BoxMap::fit(outlines, ink_box);
  std::vector<std::vector<cv::Point2d>> out;
  for (const auto& m : g.medians) {
    const sm::Polyline p = map.apply(glyph::to_sample_frame(m));
    std::vector<cv::Point2d> pts;
    for (Eigen::Index i = 0; i < p.rows(); ++i) pts.emplace_back(p(i, 0), p(i, 1));
    out.push_back(std::move(pts));
  }
  return out;
}

std::vector<std::vector<cv::Point>> order_by_prior(std::vector<std::vector<cv::Point>> chains,
                                                   const std::vector<std::vector<cv::Point2d>>& medians,
                                                   double join_gap) {
  if (chains.empty() || medians.empty()) return chains;
  std::vector<sm::Polyline> c, m;
  for (const auto& ch : chains) c.push_back(sm::resample(polyline(ch), kSpacing));
  for (const auto& md : medians) m.push_back(sm::resample(polyline(md), kSpacing));
  Eigen::MatrixXd cost(static_cast<Eigen::Index>(c.size()), static_cast<Eigen::Index>(m.size()));
  for (std::size_t i = 0; i < c.size(); ++i)
    for (std::size_t j = 0; j < m.size(); ++j)
      cost(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) =
          std::min(sm::dtw_mean(c[i], m[j]), sm::dtw_mean(c[i], sm::reversed(m[j])));
  const std::vector<int> match = sm::assign(cost);

  // Every stroke: its median, where it lies along it (for joins and direction) and its pieces.
  struct Piece {
    std::size_t chain;
    double from, to;  // arc length along the median at the chain's start and end
  };
  std::vector<std::vector<Piece>> by_median(m.size());
  std::vector<std::pair<double, std::size_t>> loose;  // (sort key, chain) of chains kept apart
  std::vector<int> owner(m.size(), -1);
  for (std::size_t i = 0; i < c.size(); ++i)
    if (match[i] >= 0) owner[static_cast<std::size_t>(match[i])] = static_cast<int>(i);
  for (std::size_t i = 0; i < c.size(); ++i) {
    std::size_t j = match[i] >= 0 ? static_cast<std::size_t>(match[i]) : 0;
    if (match[i] < 0) {  // a leftover chain: the median it lies along
      double best = std::numeric_limits<double>::infinity();
      for (std::size_t k = 0; k < m.size(); ++k)
        if (const double d = piece_distance(c[i], m[k]); d < best) best = d, j = k;
      const bool near_owner =
          owner[j] >= 0 && end_gap(chains[i], chains[static_cast<std::size_t>(owner[j])]) <= join_gap;
      if (!near_owner) {
        loose.push_back({static_cast<double>(j) + 0.5, i});
        const auto [from, to] = span_along(c[i], m[j]);
        if (to < from) std::reverse(chains[i].begin(), chains[i].end());
        continue;
      }
    }
    const auto [from, to] = span_along(c[i], m[j]);
    by_median[j].push_back({i, from, to});
  }

  std::vector<std::pair<double, std::vector<cv::Point>>> strokes;
  for (std::size_t j = 0; j < m.size(); ++j) {
    auto& pieces = by_median[j];
    if (pieces.empty()) continue;
    std::sort(pieces.begin(), pieces.end(),
              [](const Piece& a, const Piece& b) { return std::min(a.from, a.to) < std::min(b.from, b.to); });
    std::vector<cv::Point> joined;
    for (const Piece& p : pieces) {
      std::vector<cv::Point> ch = chains[p.chain];
      // A piece runs the median's way; a single chain as long as its median (a closed or hooked
      // chain projects ambiguously) also by its end points.
      bool reverse = p.to < p.from;
      if (pieces.size() == 1) reverse = !sm::same_direction(c[p.chain], m[j]);
      if (reverse) std::reverse(ch.begin(), ch.end());
      joined.insert(joined.end(), ch.begin(), ch.end());
    }
    strokes.push_back({static_cast<double>(j), std::move(joined)});
  }
  for (auto& [key, i] : loose) strokes.push_back({key, std::move(chains[i])});
  std::stable_sort(strokes.begin(), strokes.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<std::vector<cv::Point>> out;
  for (auto& s : strokes) out.push_back(std::move(s.second));
  return out;
}

}  // namespace inklearn::skeleton
