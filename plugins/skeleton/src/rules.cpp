#include "rules.hpp"

#include <algorithm>
#include <cstdlib>
#include <numeric>

#include <opencv2/imgproc.hpp>

namespace inklearn::skeleton {

bool should_reverse(const std::vector<cv::Point>& chain) {
  const cv::Point d = chain.back() - chain.front();
  return std::abs(d.x) >= std::abs(d.y) ? d.x < 0 : d.y < 0;
}

std::vector<std::size_t> writing_order(const std::vector<std::vector<cv::Point>>& chains, double row_tolerance) {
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
    std::stable_sort(order.begin() + static_cast<std::ptrdiff_t>(first), order.begin() + static_cast<std::ptrdiff_t>(last),
                     [&](std::size_t a, std::size_t b) { return box[a].x < box[b].x; });
    first = last;
  }
  return order;
}

}  // namespace inklearn::skeleton
