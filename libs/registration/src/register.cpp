// register_prior(): points, moment start, affine CPD, non-rigid CPD, per-stroke shifts, labels.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include <Eigen/SVD>

#include "estep.hpp"
#include "inklearn/core/errors.hpp"
#include "inklearn/registration/registration.hpp"
#include "labels.hpp"
#include "points.hpp"

namespace inklearn::registration {
namespace {

using Clock = std::chrono::steady_clock;

double ms_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

void check_prior(const glyph::Glyph& prior) {
  if (prior.medians.empty()) {
    throw DataError(
        "register_prior: the prior has no medians (a hanzi-writer-data entry with "
        "\"medians\" is needed: they give the strokes' order and direction)");
  }
  for (std::size_t s = 0; s < prior.medians.size(); ++s) {
    if (prior.medians[s].rows() < 2 || prior.medians[s].cols() != 2) {
      throw DataError("register_prior: median " + std::to_string(s) +
                      " of the prior needs at least 2 points of (x, y)");
    }
  }
  if (prior.strokes.size() != prior.medians.size()) {
    throw DataError("register_prior: the prior has " + std::to_string(prior.strokes.size()) + " outlines but " +
                    std::to_string(prior.medians.size()) + " medians");
  }
}

void check_options(const Options& o) {
  if (o.image_points < 8 || o.prior_points < 8 || o.control_points < 1 || !(o.max_anisotropy >= 1) ||
      o.stroke_iterations < 0 || !(o.median_spacing > 0) || !(o.max_distance_factor >= 0)) {
    throw DataError(
        "register_prior: options need image_points, prior_points >= 8, "
        "control_points >= 1, max_anisotropy >= 1, stroke_iterations >= 0, median_spacing > 0 and "
        "max_distance_factor >= 0");
  }
}

// The whole warp in image pixels: normalise by the longer side, affine, field, stroke shift.
struct Warp {
  double scale = 1;
  AffineMap affine;
  GaussianField field;
  std::vector<Eigen::Vector2d> shift;

  Points apply(const Points& pixels, std::size_t stroke) const {
    Points q = field.apply(affine.apply(pixels * scale));
    q.rowwise() += shift[stroke].transpose();
    return q / scale;
  }
};

// Same centroid and same spread (root mean square distance to the centroid) as x.
AffineMap moment_start(const Points& x, const Points& y) {
  const Eigen::RowVector2d mx = x.colwise().mean();
  const Eigen::RowVector2d my = y.colwise().mean();
  const double sx = std::sqrt((x.rowwise() - mx).squaredNorm() / static_cast<double>(x.rows()));
  const double sy = std::sqrt((y.rowwise() - my).squaredNorm() / static_cast<double>(y.rows()));
  const double s = sy > 0 ? sx / sy : 1.0;
  AffineMap m;
  m.a = s * Eigen::Matrix2d::Identity();
  m.t = mx.transpose() - s * my.transpose();
  return m;
}

// `m` with the ratio of its singular values limited to `max_ratio`, keeping the image of `pivot`:
// for a line-like prior (一) affine CPD leaves the scale across the line free.
AffineMap limit_anisotropy(const AffineMap& m, double max_ratio, const Eigen::Vector2d& pivot) {
  const Eigen::JacobiSVD<Eigen::Matrix2d> svd(m.a, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Vector2d s = svd.singularValues();
  const double mean = std::sqrt(s(0) * s(1));
  const double half = std::sqrt(max_ratio);
  if (!(mean > 0) || s(0) <= max_ratio * s(1)) return m;
  s = s.cwiseMax(mean / half).cwiseMin(mean * half);
  AffineMap out;
  out.a = svd.matrixU() * s.asDiagonal() * svd.matrixV().transpose();
  out.t = m.a * pivot + m.t - out.a * pivot;
  return out;
}

// EM steps in which each stroke may translate: the strokes compete for the data points through
// the shared posteriors; a stroke's shift is its posterior-weighted mean residual.
std::vector<Eigen::Vector2d> stroke_shifts(const Points& x, const Points& y, const std::vector<int>& stroke,
                                           std::size_t strokes, double sigma2, const Options& options) {
  std::vector<Eigen::Vector2d> shift(strokes, Eigen::Vector2d::Zero());
  detail::Estep e;
  Points ty = y;
  for (int it = 0; it < options.stroke_iterations; ++it) {
    e.run(x, ty, sigma2, options.nonrigid.cpd.outlier_weight);
    std::vector<Eigen::Vector2d> num(strokes, Eigen::Vector2d::Zero());
    std::vector<double> den(strokes, 1e-3);
    for (Eigen::Index m = 0; m < y.rows(); ++m) {
      const auto s = static_cast<std::size_t>(stroke[static_cast<std::size_t>(m)]);
      num[s] += (e.px.row(m) - e.p1(m) * ty.row(m)).transpose();
      den[s] += e.p1(m);
    }
    for (std::size_t s = 0; s < strokes; ++s) shift[s] += num[s] / den[s];
    for (Eigen::Index m = 0; m < y.rows(); ++m) {
      ty.row(m) = y.row(m) + shift[static_cast<std::size_t>(stroke[static_cast<std::size_t>(m)])].transpose();
    }
    sigma2 = detail::update_sigma2(e, x, ty, options.nonrigid.cpd.sigma2_min);
  }
  return shift;
}

// The per-stroke shifts as one row per prior point.
Points shift_rows(const std::vector<Eigen::Vector2d>& shift, const std::vector<int>& stroke) {
  Points out(static_cast<Eigen::Index>(stroke.size()), 2);
  for (std::size_t m = 0; m < stroke.size(); ++m) {
    out.row(static_cast<Eigen::Index>(m)) = shift[static_cast<std::size_t>(stroke[m])].transpose();
  }
  return out;
}

glyph::Outline warp_outline(const glyph::Outline& outline, const Warp& warp, std::size_t s) {
  glyph::Outline out;
  out.bounds.setEmpty();
  for (const glyph::Contour& c : outline.contours) {
    out.contours.push_back(warp.apply(c, s));
    for (Eigen::Index i = 0; i < c.rows(); ++i) {
      out.bounds.extend(out.contours.back().row(i).transpose());
    }
  }
  return out;
}

// Share of `points` (image frame) within `near` px of ink.
double on_ink_share(const detail::Ink& ink, const Eigen::MatrixXd& points, float near) {
  int on = 0;
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const int col = static_cast<int>(std::floor(points(i, 0)));
    const int row = static_cast<int>(std::floor(points(i, 1)));
    on += col >= 0 && row >= 0 && col < ink.to_ink.cols && row < ink.to_ink.rows &&
          ink.to_ink.at<float>(row, col) <= near;
  }
  return points.rows() ? static_cast<double>(on) / static_cast<double>(points.rows()) : 0.0;
}

Confidence confidence_of(const detail::Ink& ink, const detail::Labelling& labels,
                         const std::vector<Eigen::MatrixXd>& medians, const Points& global,
                         const Points& final_points) {
  Confidence c;
  const float near = static_cast<float>(std::max(1.5, 0.5 * ink.half_width));
  c.ink_explained = static_cast<double>(labels.explained) / ink.count;
  c.ink_in_outlines = static_cast<double>(labels.inside_ink) / ink.count;
  c.outlines_on_ink = labels.inside ? static_cast<double>(labels.inside_ink) / labels.inside : 0.0;
  c.weakest_stroke_on_ink = 1.0;
  double on = 0;
  double all = 0;
  for (const auto& m : medians) {
    const double share = on_ink_share(ink, m, near);
    c.weakest_stroke_on_ink = std::min(c.weakest_stroke_on_ink, share);
    on += share * static_cast<double>(m.rows());
    all += static_cast<double>(m.rows());
  }
  c.median_on_ink = all > 0 ? on / all : 0.0;
  c.global_on_ink = on_ink_share(ink, global, near);
  c.displacement_px = std::sqrt((final_points - global).squaredNorm() / static_cast<double>(global.rows()));
  c.score = std::min(c.median_on_ink, 0.5 * (c.ink_in_outlines + c.outlines_on_ink));
  return c;
}

}  // namespace

Result register_prior(const glyph::Glyph& prior, const GrayImage& image, const Options& options) {
  check_options(options);
  check_prior(prior);
  const auto t0 = Clock::now();
  const detail::Ink ink = detail::analyse_ink(image, options);
  const glyph::PixelGlyph pixels = glyph::to_pixels(prior, image.width, image.height);
  const detail::PriorPoints pp = detail::prior_points(pixels.medians, options.prior_points);
  Warp warp;
  warp.scale = 1.0 / std::max(image.width, image.height);
  const Points x = detail::skeleton_points(ink.skeleton, image.width, image.height, options.image_points) * warp.scale;
  if (x.rows() < 3) {
    throw DataError("register_prior: the ink has fewer than 3 skeleton points; not a character");
  }
  const Points y = pp.points * warp.scale;
  const auto t1 = Clock::now();
  const AffineMap start = moment_start(x, y);
  const AffineResult affine = affine_cpd(x, start.apply(y), options.affine);
  warp.affine = limit_anisotropy(start.then(affine.map), options.max_anisotropy, y.colwise().mean().transpose());
  const Points ya = warp.affine.apply(y);
  const auto t2 = Clock::now();
  NonrigidResult nonrigid{{farthest_points(ya, 1), Eigen::MatrixX2d::Zero(1, 2), 1.0}, affine.sigma2, 0};
  if (options.use_nonrigid) {
    const Points control = farthest_points(ya, options.control_points);
    nonrigid = nonrigid_cpd(x, ya, control, options.nonrigid, affine.sigma2);
  }
  warp.field = nonrigid.field;
  const auto t3 = Clock::now();
  warp.shift = stroke_shifts(x, warp.field.apply(ya), pp.stroke, prior.medians.size(), nonrigid.sigma2, options);
  const auto t4 = Clock::now();
  Result r;
  r.width = image.width;
  r.height = image.height;
  for (std::size_t s = 0; s < prior.medians.size(); ++s) {
    r.medians.push_back(warp.apply(detail::resample(pixels.medians[s], options.median_spacing), s));
    r.outlines.push_back(warp_outline(pixels.outlines[s], warp, s));
  }
  detail::Labelling labels =
      detail::label_ink(ink, r.outlines, r.medians, options.max_distance_factor * ink.half_width);
  const Points final_points = (warp.field.apply(ya) + shift_rows(warp.shift, pp.stroke)) / warp.scale;
  r.confidence = confidence_of(ink, labels, r.medians, ya / warp.scale, final_points);
  r.accepted = r.confidence.score >= options.min_confidence;
  r.labels = std::move(labels.labels);
  r.stroke_pixels = std::move(labels.stroke_pixels);
  r.affine_iterations = affine.iterations;
  r.nonrigid_iterations = nonrigid.iterations;
  const auto t5 = Clock::now();
  r.timings = {ms_between(t0, t1), ms_between(t1, t2), ms_between(t2, t3),
               ms_between(t3, t4), ms_between(t4, t5), ms_between(t0, t5)};
  return r;
}

void require_accepted(const Result& result, const Options& options) {
  if (result.accepted) return;
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "the prior does not match the image: %.1f %% of the ink lies inside its registered "
                "outlines and %.1f %% of their area is ink, %.1f %% of its registered medians lie on ink "
                "(confidence %.3f < %.3f); is it the prior of another character?",
                100 * result.confidence.ink_in_outlines, 100 * result.confidence.outlines_on_ink,
                100 * result.confidence.median_on_ink, result.confidence.score, options.min_confidence);
  throw DataError(buf);
}

}  // namespace inklearn::registration
