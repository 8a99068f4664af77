// Outlines in the image frame: Bézier flattening, the em-to-pixel map, and the geometry tests
// (winding number, containment, distances). See glyph.hpp for the coordinate frames.
#include <algorithm>
#include <cmath>
#include <limits>

#include "detail.hpp"
#include "inklearn/glyph/glyph.hpp"

namespace inklearn::glyph {
namespace {

// ---- Bézier flattening -----------------------------------------------------------------------

constexpr int kMaxDepth = 20;

template <class Emit>
void flatten_quad(const Eigen::Vector2d& p0, const Eigen::Vector2d& p1, const Eigen::Vector2d& p2, double tol,
                  int depth, Emit& emit) {
  // The curve stays within |p0 - 2 p1 + p2| / 4 of its chord.
  if (depth >= kMaxDepth || (p0 - 2 * p1 + p2).norm() / 4 <= tol) {
    emit(p2);
    return;
  }
  const Eigen::Vector2d a = (p0 + p1) / 2, b = (p1 + p2) / 2, m = (a + b) / 2;
  flatten_quad(p0, a, m, tol, depth + 1, emit);
  flatten_quad(m, b, p2, tol, depth + 1, emit);
}

template <class Emit>
void flatten_cubic(const Eigen::Vector2d& p0, const Eigen::Vector2d& p1, const Eigen::Vector2d& p2,
                   const Eigen::Vector2d& p3, double tol, int depth, Emit& emit) {
  // The curve stays within 3/4 max(|p0 - 2 p1 + p2|, |p1 - 2 p2 + p3|) of its chord.
  const double dev = 0.75 * std::max((p0 - 2 * p1 + p2).norm(), (p1 - 2 * p2 + p3).norm());
  if (depth >= kMaxDepth || dev <= tol) {
    emit(p3);
    return;
  }
  const Eigen::Vector2d a = (p0 + p1) / 2, b = (p1 + p2) / 2, c = (p2 + p3) / 2;
  const Eigen::Vector2d ab = (a + b) / 2, bc = (b + c) / 2, m = (ab + bc) / 2;
  flatten_cubic(p0, a, ab, m, tol, depth + 1, emit);
  flatten_cubic(m, bc, c, p3, tol, depth + 1, emit);
}

double point_segment_distance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

}  // namespace

Outline flatten(const Path& path, const EmTransform& transform, double tolerance) {
  if (!(tolerance > 0)) throw DataError("flatten: the tolerance must be > 0 pixels");
  Outline out;
  std::vector<Eigen::Vector2d> current;
  Eigen::Vector2d pen = Eigen::Vector2d::Zero(), start = pen;
  auto emit = [&](const Eigen::Vector2d& p) {
    if (current.empty() || (p - current.back()).squaredNorm() > 1e-24) current.push_back(p);
  };
  auto finish = [&] {
    if (current.size() >= 2 && (current.front() - current.back()).squaredNorm() <= 1e-24) current.pop_back();
    if (current.size() >= 3) {
      Contour c(static_cast<Eigen::Index>(current.size()), 2);
      for (std::size_t i = 0; i < current.size(); ++i) {
        c.row(static_cast<Eigen::Index>(i)) = current[i].transpose();
        out.bounds.extend(current[i]);
      }
      out.contours.push_back(std::move(c));
    }
    current.clear();
  };
  for (const PathCommand& cmd : path) {
    if (cmd.op == PathCommand::Op::kMove) {
      finish();
      pen = start = transform(cmd.points[0]);
      emit(pen);
      continue;
    }
    if (cmd.op == PathCommand::Op::kClose) {
      finish();
      pen = start;
      continue;
    }
    if (current.empty()) emit(pen);  // a drawing command right after Z starts at the subpath start
    if (cmd.op == PathCommand::Op::kLine) {
      pen = transform(cmd.points[0]);
      emit(pen);
    } else if (cmd.op == PathCommand::Op::kQuad) {
      const Eigen::Vector2d c = transform(cmd.points[0]), e = transform(cmd.points[1]);
      flatten_quad(pen, c, e, tolerance, 0, emit);
      pen = e;
    } else {
      const Eigen::Vector2d c1 = transform(cmd.points[0]), c2 = transform(cmd.points[1]), e = transform(cmd.points[2]);
      flatten_cubic(pen, c1, c2, e, tolerance, 0, emit);
      pen = e;
    }
  }
  finish();
  return out;
}

PixelGlyph to_pixels(const Glyph& glyph, int width, int height, double tolerance) {
  detail::check_size(width, height, "to_pixels");
  const EmTransform t = EmTransform::for_image(width, height);
  PixelGlyph out;
  out.width = width;
  out.height = height;
  for (std::size_t i = 0; i < glyph.strokes.size(); ++i) {
    out.outlines.push_back(flatten(glyph.strokes[i], t, tolerance));
    const Eigen::MatrixXd& m = glyph.medians[i];
    Eigen::MatrixXd pm(m.rows(), 2);
    for (Eigen::Index r = 0; r < m.rows(); ++r) pm.row(r) = t(m.row(r).transpose()).transpose();
    out.medians.push_back(std::move(pm));
  }
  return out;
}

Eigen::MatrixXd to_sample_frame(const Eigen::MatrixXd& image_points) { return image_points.array() - 0.5; }

int winding_number(const Outline& outline, const Eigen::Vector2d& p) {
  int winding = 0;
  for (const Contour& c : outline.contours) {
    const Eigen::Index n = c.rows();
    for (Eigen::Index i = 0; i < n; ++i) {
      const Eigen::Index j = (i + 1) % n;
      const double y0 = c(i, 1), y1 = c(j, 1);
      const bool down = y0 <= p.y() && p.y() < y1, up = y1 <= p.y() && p.y() < y0;
      if (!down && !up) continue;
      const double x = c(i, 0) + (p.y() - y0) * (c(j, 0) - c(i, 0)) / (y1 - y0);
      if (x > p.x()) winding += down ? 1 : -1;
    }
  }
  return winding;
}

bool contains(const Outline& outline, const Eigen::Vector2d& p, FillRule rule) {
  if (outline.contours.empty() || !outline.bounds.contains(p)) return false;
  const int w = winding_number(outline, p);
  return rule == FillRule::kNonZero ? w != 0 : (w & 1) != 0;
}

double distance_to_outline(const Outline& outline, const Eigen::Vector2d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const Contour& c : outline.contours) {
    const Eigen::Index n = c.rows();
    for (Eigen::Index i = 0; i < n; ++i)
      best = std::min(best, point_segment_distance(p, c.row(i).transpose(), c.row((i + 1) % n).transpose()));
  }
  return best;
}

double distance_to_polyline(const Eigen::MatrixXd& polyline, const Eigen::Vector2d& p) {
  if (polyline.rows() == 0 || polyline.cols() != 2)
    throw DataError("distance_to_polyline: the polyline must be M x 2 with M >= 1");
  if (polyline.rows() == 1) return (polyline.row(0).transpose() - p).norm();
  double best = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i + 1 < polyline.rows(); ++i)
    best = std::min(best, point_segment_distance(p, polyline.row(i).transpose(), polyline.row(i + 1).transpose()));
  return best;
}

}  // namespace inklearn::glyph
