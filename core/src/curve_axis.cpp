#include "inklearn/core/curve_axis.hpp"

#include <algorithm>
#include <cmath>

namespace inklearn::curve {
namespace {

constexpr double kPi = 3.14159265358979323846;

// f(z) = 2c^2 z^3 + k z - y1 is half the derivative of the squared distance; f'(z) > 0 at minima.
struct Cubic {
  double c2x2, k, y1;
  double f(double z) const { return (c2x2 * z * z + k) * z - y1; }
  double df(double z) const { return 3.0 * c2x2 * z * z + k; }
};

double polish(const Cubic& q, double z) {
  for (int i = 0; i < 4; ++i) {
    const double d = q.df(z);
    if (d == 0.0) break;
    const double step = q.f(z) / d;
    z -= step;
    if (std::abs(step) <= 1e-15 * (1.0 + std::abs(z))) break;
  }
  return z;
}

// The single root of a strictly increasing cubic (k > 0): it lies between 0 and y1/k. Newton
// safeguarded by bisection, so it is exact even when c is tiny and Cardano's formula cancels.
double monotone_root(const Cubic& q) {
  if (q.y1 == 0.0) return 0.0;
  double lo = std::min(0.0, q.y1 / q.k), hi = std::max(0.0, q.y1 / q.k);
  double z = q.y1 / q.k;
  for (int i = 0; i < 100; ++i) {
    const double fz = q.f(z);
    if (fz == 0.0) return z;
    if (fz > 0.0)
      hi = z;
    else
      lo = z;
    double next = z - fz / q.df(z);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - z) <= 1e-16 * (1.0 + std::abs(z))) return next;
    z = next;
  }
  return z;
}

}  // namespace

Projection project(double c, double b, double y1, double y2, ProjectionRule rule) {
  Projection out;
  auto distance = [&](double z) { return std::hypot(z - y1, c * z * z + b - y2); };
  if (c == 0.0) {
    out.count = 1;
    out.z[0] = y1;
    out.distance[0] = std::abs(y2 - b);
    return out;
  }
  const Cubic q{2.0 * c * c, 2.0 * c * (b - y2) + 1.0, y1};
  double roots[3];
  int n = 0;
  if (q.k > 0.0) {
    roots[n++] = monotone_root(q);
  } else {
    // Depressed cubic z^3 + P z + Q = 0 with P <= 0.
    const double P = q.k / q.c2x2, Q = -y1 / q.c2x2;
    const double disc = 4.0 * P * P * P + 27.0 * Q * Q;
    if (disc < 0.0) {
      const double r = 2.0 * std::sqrt(-P / 3.0);
      const double arg = std::clamp(3.0 * Q / (P * r), -1.0, 1.0);
      const double phi = std::acos(arg) / 3.0;
      for (int j = 0; j < 3; ++j) roots[n++] = polish(q, r * std::cos(phi - 2.0 * kPi * j / 3.0));
    } else {
      const double s = std::sqrt(disc / 108.0);
      const double t = -Q / 2.0;
      const double A = std::cbrt(t >= 0.0 ? t + s : t - s);
      roots[n++] = polish(q, A == 0.0 ? 0.0 : A - P / (3.0 * A));
    }
  }
  std::sort(roots, roots + n);
  double best = 0.0;
  int best_j = -1;
  for (int j = 0; j < n; ++j) {
    const double z = roots[j];
    if (j > 0 && std::abs(z - roots[j - 1]) <= 1e-12 * (1.0 + std::abs(z))) continue;  // double root
    const bool minimum = q.df(z) >= 0.0;
    if (rule == ProjectionRule::kMinima && !minimum && n > 1) continue;
    const double d = distance(z);
    if (rule == ProjectionRule::kNearest) {
      if (best_j < 0 || d < best) {
        best = d;
        best_j = j;
        out.z[0] = z;
        out.distance[0] = d;
        out.count = 1;
      }
      continue;
    }
    out.z[static_cast<std::size_t>(out.count)] = z;
    out.distance[static_cast<std::size_t>(out.count)] = d;
    ++out.count;
  }
  return out;
}

double arc_length(double c, double z) {
  const double a = 2.0 * std::abs(c) * z;
  if (std::abs(a) < 2e-4) return z + (2.0 / 3.0) * c * c * z * z * z;
  return 0.5 * z * std::sqrt(1.0 + a * a) + std::asinh(a) / (4.0 * std::abs(c));
}

double abscissa_at_arc_length(double c, double s) {
  if (c == 0.0 || s == 0.0) return s;
  // s(z) is odd, increasing, convex for z > 0 and |z| <= |s|: Newton from z = s converges
  // monotonically.
  double z = s;
  for (int i = 0; i < 60; ++i) {
    const double step = (arc_length(c, z) - s) / std::sqrt(1.0 + 4.0 * c * c * z * z);
    z -= step;
    if (std::abs(step) <= 1e-15 * (1.0 + std::abs(z))) break;
  }
  return z;
}

}  // namespace inklearn::curve
