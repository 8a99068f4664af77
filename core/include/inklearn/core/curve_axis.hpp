#pragma once
/// \file curve_axis.hpp
/// Geometry of a parabola axis y2 = c*y1^2 + b in a component's local frame (method.md §2.3):
/// projection of a point (roots of the cubic of Eq. 7), signed arc length from the vertex
/// (Eq. 9) and its inverse. All functions are exact for c = 0 (a straight axis).
#include <array>

#include "inklearn/core/export.hpp"

namespace inklearn::curve {

/// Which roots of the projection cubic are kept (method.md §2.3.3).
enum class ProjectionRule : int {
  kMinima = 0,    ///< the roots that are distance minima (1 or 2; default)
  kAllRoots = 1,  ///< every real root (1 or 3; the paper's literal reading)
  kNearest = 2,   ///< only the closest root
};

/// Feet of the perpendiculars from (y1, y2) to the parabola: foot abscissas z (the axis point is
/// (z, c z^2 + b)), their count, and their distances.
struct Projection {
  int count = 0;
  std::array<double, 3> z{};
  std::array<double, 3> distance{};
};

/// Projects local point (y1, y2) onto y = c x^2 + b. Closed form (Cardano / trigonometric) with
/// Newton polish on the unnormalised cubic; exact for c = 0.
INKLEARN_CORE_EXPORT Projection project(double c, double b, double y1, double y2,
                                        ProjectionRule rule = ProjectionRule::kMinima);

/// Signed arc length from the vertex (0, b) to abscissa z: s(z) = z/2 sqrt(1+4c^2z^2) +
/// asinh(2|c|z)/(4|c|), with a series for small |c z|.
INKLEARN_CORE_EXPORT double arc_length(double c, double z);

/// Inverse of arc_length: the abscissa z with arc_length(c, z) = s (Newton, monotone).
INKLEARN_CORE_EXPORT double abscissa_at_arc_length(double c, double s);

}  // namespace inklearn::curve
