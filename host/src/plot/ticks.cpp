#include <algorithm>
#include <cmath>
#include <cstdio>

#include "inklearn/host/plot.hpp"

namespace inklearn::host::plot {

Color palette(int index) {
  // Okabe & Ito (2008), without black: distinguishable with the common colour-vision deficiencies.
  static const Color kColors[] = {{0, 114, 178},   {230, 159, 0},  {0, 158, 115}, {213, 94, 0},
                                  {204, 121, 167}, {86, 180, 233}, {240, 228, 66}};
  constexpr int n = static_cast<int>(sizeof(kColors) / sizeof(kColors[0]));
  return kColors[((index % n) + n) % n];
}

Color sequential(double f) {
  // viridis (matplotlib) at 9 evenly spaced stops, interpolated linearly.
  static const Color kStops[] = {{68, 1, 84},    {71, 44, 122}, {59, 81, 139},  {44, 113, 142}, {33, 144, 141},
                                 {39, 173, 129}, {92, 200, 99}, {170, 220, 50}, {253, 231, 37}};
  constexpr int n = static_cast<int>(sizeof(kStops) / sizeof(kStops[0]));
  const double x = (std::isfinite(f) ? std::clamp(f, 0.0, 1.0) : 0.0) * (n - 1);
  const int i = std::min(static_cast<int>(x), n - 2);
  const double w = x - i;
  const auto mix = [w](std::uint8_t a, std::uint8_t b) {
    return static_cast<std::uint8_t>(std::lround((1.0 - w) * a + w * b));
  };
  return {mix(kStops[i].r, kStops[i + 1].r), mix(kStops[i].g, kStops[i + 1].g), mix(kStops[i].b, kStops[i + 1].b)};
}

std::vector<double> nice_ticks(double lo, double hi, int target, double min_step) {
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
  step = std::max(step, min_step);
  // Multiples k * step (no accumulated rounding); -0 is printed as 0.
  for (double k = std::ceil(lo / step - 1e-9); k * step <= hi + step * 1e-9; k += 1.0)
    ticks.push_back(k == 0.0 ? 0.0 : k * step);
  return ticks;
}

std::string tick_label(double value, double step) {
  if (value == 0.0) return "0";  // -0 too
  char buf[40];
  const double magnitude = std::max(std::fabs(value), std::fabs(step));
  if (!std::isfinite(value) || !(step > 0.0) || magnitude >= 1e6 || magnitude < 1e-4) {
    std::snprintf(buf, sizeof(buf), "%g", value);
  } else {  // the decimals of the step (1, 2 or 5 times a power of ten)
    const int decimals = std::clamp(static_cast<int>(std::ceil(-std::log10(step) - 1e-9)), 0, 10);
    std::snprintf(buf, sizeof(buf), "%.*f", decimals, value);
  }
  return buf;
}

}  // namespace inklearn::host::plot
