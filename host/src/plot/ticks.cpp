#include <cmath>

#include "inklearn/host/plot.hpp"

namespace inklearn::host::plot {

Color palette(int index) {
  // Okabe & Ito (2008), without black: distinguishable with the common colour-vision deficiencies.
  static const Color kColors[] = {{0, 114, 178}, {230, 159, 0}, {0, 158, 115}, {213, 94, 0},
                                  {204, 121, 167}, {86, 180, 233}, {240, 228, 66}};
  constexpr int n = static_cast<int>(sizeof(kColors) / sizeof(kColors[0]));
  return kColors[((index % n) + n) % n];
}

std::vector<double> nice_ticks(double lo, double hi, int target) {
  std::vector<double> ticks;
  if (!std::isfinite(lo) || !std::isfinite(hi) || target < 1) return ticks;
  if (hi < lo) std::swap(lo, hi);
  const double span = hi - lo > 0.0 ? hi - lo : (std::fabs(lo) > 0.0 ? std::fabs(lo) : 1.0);
  const double raw = span / target;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double step = magnitude;
  for (const double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * magnitude;
    if (step >= raw) break;
  }
  // Multiples k * step (no accumulated rounding); -0 is printed as 0.
  for (double k = std::ceil(lo / step - 1e-9); k * step <= hi + step * 1e-9; k += 1.0)
    ticks.push_back(k == 0.0 ? 0.0 : k * step);
  return ticks;
}

}  // namespace inklearn::host::plot
