#include "rules.hpp"

#include <algorithm>
#include <cstdlib>
#include <numeric>

#include <opencv2/imgproc.hpp>

namespace inklearn::skeleton {

namespace {

// Mean thickness over the first `k` points of `chain` (from its front, or from its back).
double end_thickness(const std::vector<cv::Point>& chain, const cv::Mat& thickness, std::size_t k, bool back) {
  double sum = 0;
  for (std::size_t i = 0; i < k; ++i) sum += thickness.at<float>(chain[back ? chain.size() - 1 - i : i]);
  return sum / static_cast<double>(k);
}

}  // namespace

bool should_reverse(const std::vector<cv::Point>& chain, const cv::Mat& thickness) {
  const cv::Point d = chain.back() - chain.front();
  const bool plain = std::abs(d.x) >= std::abs(d.y) ? d.x < 0 : d.y < 0;
  const bool rising_flat = std::abs(d.x) >= std::abs(d.y) && d.x * d.y < 0 && std::abs(d.y) >= 0.3 * std::abs(d.x);
  if (thickness.empty() || !rising_flat || chain.size() < 10) return plain;
  const std::size_t k = chain.size() / 4;
  return end_thickness(chain, thickness, k, true) > end_thickness(chain, thickness, k, false);
}

namespace {

bool horizontal(const std::vector<cv::Point>& c) {
  const cv::Point d = c.back() - c.front();
  return std::abs(d.x) >= std::abs(d.y);
}

// True when a and b pass within 1.5 px of each other away from the ends of both.
bool cross(const std::vector<cv::Point>& a, const std::vector<cv::Point>& b, double margin) {
  const auto m = static_cast<std::size_t>(margin);
  if (a.size() <= 2 * m || b.size() <= 2 * m) return false;
  for (std::size_t i = m; i + m < a.size(); ++i)
    for (std::size_t j = m; j + m < b.size(); ++j) {
      const cv::Point d = a[i] - b[j];
      if (d.x * d.x + d.y * d.y <= 2) return true;
    }
  return false;
}

}  // namespace

std::vector<std::size_t> writing_order(const std::vector<std::vector<cv::Point>>& chains, double row_tolerance,
                                       bool crossings, double margin) {
  std::vector<cv::Rect> box;
  for (const auto& c : chains) box.push_back(cv::boundingRect(c));
  std::vector<std::size_t> order(chains.size());
  std::iota(order.begin(), order.end(), 0);
  // Sort by top, then group tops within the tolerance of the group's first one and sort each
  // group left to right (a plain comparator with a tolerance would not be a strict weak order).
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return box[a].y < box[b].y; });
  for (std::size_t first = 0; first < order.size();) {
    std::size_t last = first + 1;
    while (last < order.size() && box[order[last]].y - box[order[first]].y <= row_tolerance) ++last;
    std::stable_sort(order.begin() + static_cast<std::ptrdiff_t>(first),
                     order.begin() + static_cast<std::ptrdiff_t>(last),
                     [&](std::size_t a, std::size_t b) { return box[a].x < box[b].x; });
    first = last;
  }
  if (!crossings) return order;
  // must_follow[v] = the horizontal strokes that a vertical stroke v crosses.
  std::vector<std::vector<std::size_t>> must_follow(chains.size());
  for (std::size_t a = 0; a < chains.size(); ++a)
    for (std::size_t b = 0; b < chains.size(); ++b)
      if (horizontal(chains[a]) && !horizontal(chains[b]) && cross(chains[a], chains[b], margin))
        must_follow[b].push_back(a);
  // Take, each time, the first stroke of the base order whose horizontals are all written (the
  // first one left if the constraints form a cycle).
  std::vector<std::size_t> result;
  std::vector<char> written(chains.size(), 0);
  while (result.size() < order.size()) {
    std::size_t pick = order.size();
    for (std::size_t k = 0; k < order.size() && pick == order.size(); ++k) {
      const std::size_t s = order[k];
      if (written[s]) continue;
      const auto& pre = must_follow[s];
      if (std::all_of(pre.begin(), pre.end(), [&](std::size_t p) { return written[p] != 0; })) pick = k;
    }
    if (pick == order.size())
      pick = static_cast<std::size_t>(
          std::find_if(order.begin(), order.end(), [&](std::size_t s) { return !written[s]; }) - order.begin());
    written[order[pick]] = 1;
    result.push_back(order[pick]);
  }
  return result;
}

}  // namespace inklearn::skeleton
