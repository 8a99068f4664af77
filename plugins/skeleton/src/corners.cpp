#include "corners.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace inklearn::skeleton {
namespace {

double angle_deg(const cv::Point2d& d) { return std::atan2(d.y, d.x) * 180.0 / std::numbers::pi; }

bool within(double a, double lo, double hi) { return a >= lo && a <= hi; }

cv::Point2d unit(const cv::Point2d& d) {
  const double n = std::hypot(d.x, d.y);
  return n > 0 ? d * (1.0 / n) : cv::Point2d(0, 0);
}

struct Corner {
  std::size_t at;
  double turn;  // degrees
};

// Disallowed corners of `c` (`closed`: its first pixel repeats as its last), as local maxima of the
// turn, sorted by position; none within min_piece of an index in `joins`.
std::vector<Corner> find_corners(const std::vector<cv::Point>& c, const std::vector<std::size_t>& joins,
                                 const CornerOptions& o, bool closed) {
  const int n = static_cast<int>(c.size()) - (closed ? 1 : 0);
  const int k = std::max(2, static_cast<int>(std::lround(o.arm)));
  if (n < 2 * k + 1 && !closed) return {};
  auto at = [&](int i) { return cv::Point2d(c[static_cast<std::size_t>(closed ? ((i % n) + n) % n : i)]); };
  std::vector<double> turn(static_cast<std::size_t>(n), 0.0);
  std::vector<cv::Point2d> in(static_cast<std::size_t>(n)), out(static_cast<std::size_t>(n));
  for (int i = closed ? 0 : k; i < (closed ? n : n - k); ++i) {
    in[static_cast<std::size_t>(i)] = unit(at(i) - at(i - k));
    out[static_cast<std::size_t>(i)] = unit(at(i + k) - at(i));
    const double cosine = std::clamp(in[static_cast<std::size_t>(i)].dot(out[static_cast<std::size_t>(i)]), -1.0, 1.0);
    turn[static_cast<std::size_t>(i)] = std::acos(cosine) * 180.0 / std::numbers::pi;
  }
  std::vector<Corner> corners;
  for (int i = 0; i < n; ++i) {
    const double t = turn[static_cast<std::size_t>(i)];
    if (t < o.min_turn_deg) continue;
    bool peak = true;
    for (int j = i - k; j <= i + k && peak; ++j) {
      if (j == i) continue;
      const int jj = closed ? ((j % n) + n) % n : j;
      if (jj < 0 || jj >= n) continue;
      const double tj = turn[static_cast<std::size_t>(jj)];
      peak = tj < t || (tj == t && jj > i);
    }
    if (!peak) continue;
    const cv::Point2d a = in[static_cast<std::size_t>(i)], b = out[static_cast<std::size_t>(i)];
    if (turn_allowed(a, b) || turn_allowed(-b, -a)) continue;
    const bool near_join = std::any_of(joins.begin(), joins.end(), [&](std::size_t j) {
      const int d = std::abs(static_cast<int>(j) - i);
      return (closed ? std::min(d, n - d) : d) < o.min_piece;
    });
    if (near_join) continue;
    if (!closed) {
      const double before = i, after = n - 1 - i;  // px of chain on each side
      if (std::min(before, after) < o.min_piece) continue;
      const bool hook_after = after <= o.max_hook && hook_turn(a, b);
      const bool hook_before = before <= o.max_hook && hook_turn(-b, -a);  // travelled backwards
      if (hook_after || hook_before) continue;
    }
    corners.push_back({static_cast<std::size_t>(i), t});
  }
  return corners;
}

}  // namespace

bool turn_allowed(const cv::Point2d& d1, const cv::Point2d& d2) {
  const double a1 = angle_deg(d1), a2 = angle_deg(d2);
  if (within(a1, -35, 35) && within(a2, 45, 165)) return true;   // 横折, 横撇: right, then down / down-left
  if (within(a1, 55, 125) && within(a2, -45, 30)) return true;   // 竖折, 竖弯: down, then right
  if (within(a1, 100, 170) && within(a2, -70, 25)) return true;  // 撇折: down-left, then right / up-right
  return false;
}

bool hook_turn(const cv::Point2d& d1, const cv::Point2d& d2) {
  return (d1.y > 0.5 && d2.x < 0.2 && d2.y < 0.35) || d2.y < -0.3;
}

std::vector<std::vector<cv::Point>> split_at_corners(const std::vector<Chain>& chains, const CornerOptions& options) {
  std::vector<std::vector<cv::Point>> out;
  for (const Chain& chain : chains) {
    std::vector<cv::Point> c = chain.pixels;
    std::vector<std::size_t> joins = chain.joins;
    const bool closed = c.size() > 3 && c.front() == c.back();
    if (closed) {
      const std::vector<Corner> corners = find_corners(c, joins, options, true);
      if (corners.empty()) {
        out.push_back(std::move(c));
        continue;
      }
      // Open the loop at its sharpest disallowed corner.
      const std::size_t at = std::max_element(corners.begin(), corners.end(), [](const Corner& a, const Corner& b) {
                               return a.turn < b.turn;
                             })->at;
      const std::size_t n = c.size() - 1;
      std::vector<cv::Point> open(c.begin() + static_cast<std::ptrdiff_t>(at), c.end() - 1);
      open.insert(open.end(), c.begin(), c.begin() + static_cast<std::ptrdiff_t>(at) + 1);
      c = std::move(open);
      for (std::size_t& j : joins) j = (j + n - at) % n;
    }
    std::size_t first = 0;
    for (const Corner& k : find_corners(c, joins, options, false)) {
      out.emplace_back(c.begin() + static_cast<std::ptrdiff_t>(first),
                       c.begin() + static_cast<std::ptrdiff_t>(k.at) + 1);
      first = k.at;
    }
    out.emplace_back(c.begin() + static_cast<std::ptrdiff_t>(first), c.end());
  }
  return out;
}

}  // namespace inklearn::skeleton
