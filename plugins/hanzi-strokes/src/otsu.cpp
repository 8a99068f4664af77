#include "otsu.hpp"

#include <array>
#include <cstdint>

namespace inklearn::hanzi_strokes {

int otsu_threshold(const GrayImage& image) {
  std::array<double, 256> hist{};
  for (std::uint8_t p : image.pixels) hist[p] += 1.0;
  double total_sum = 0;
  for (int g = 0; g < 256; ++g) total_sum += g * hist[static_cast<std::size_t>(g)];
  const double n = static_cast<double>(image.pixels.size());
  double below = 0, below_sum = 0, best = -1;
  int best_t = 128;
  for (int t = 1; t < 256; ++t) {  // classes [0, t) and [t, 255]
    below += hist[static_cast<std::size_t>(t - 1)];
    below_sum += (t - 1) * hist[static_cast<std::size_t>(t - 1)];
    const double above = n - below;
    if (below == 0 || above == 0) continue;
    const double diff = below_sum / below - (total_sum - below_sum) / above;
    const double between = below * above * diff * diff;
    if (between > best) {
      best = between;
      best_t = t;
    }
  }
  return best_t;
}

}  // namespace inklearn::hanzi_strokes
