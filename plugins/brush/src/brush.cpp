// Plugin "brush" (kind renderer): the brush-ellipse model of method.md §7 / paper Eq. 36.
//
// Each trajectory is densified to arc-length steps <= `step` px (positions and covariances
// interpolated linearly). At every resulting point x_t the ellipse
//   { q : (q - x_t)^T (k Sigma_t)^-1 (q - x_t) <= 1 },  k = `scale`
// is filled on a coverage grid `antialias` times finer than the canvas in each direction; the
// union over all points of all strokes is the ink. A pixel's gray value is 255 minus 255 times
// its covered fraction of subsamples (antialias = 1: ink where the pixel centre is covered).
//
// Coordinates: pixel (col, row) has its centre at (u, v) = (col, row); subsample (i, j) of it sits
// at (col - 1/2 + (i + 1/2) / a, row - 1/2 + (j + 1/2) / a). Each ellipse is filled row by row over
// its bounding box: the covered subsamples of a row are an interval given by a quadratic (the
// intervals of all its rows in one vectorised pass, row_spans), so the cost is one memset per
// covered row and there is no per-pixel test and no allocation per ellipse.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include "inklearn/core/errors.hpp"
#include "inklearn/core/kinds/renderer.hpp"
#include "inklearn/core/params.hpp"
#include "inklearn/core/plugin.hpp"
#include "inklearn/simd/clones.hpp"

namespace {

using inklearn::ParamSpec;
using inklearn::ParamType;

constexpr ParamSpec kParams[] = {
    {"scale", ParamType::kNumber, "3", 1e-6, 1e4, nullptr, false,
     "Factor k of the brush ellipse (q - x)^T (k Sigma)^-1 (q - x) <= 1; 3 is the paper's sqrt(3 Sigma) (a band whose "
     "across-variance is h^2/3 is drawn with half-width h); 9 is the 3-sigma ellipse."},
    {"antialias", ParamType::kInteger, "4", 1, 16, nullptr, false,
     "Supersampling factor per direction: 1 renders binary ink (pixel centre inside an ellipse), a > 1 gives gray "
     "edges from the covered fraction of a x a subsamples."},
    {"step", ParamType::kNumber, "0.5", 0.01, 0.5, nullptr, false,
     "Largest arc-length distance, in px, between consecutive brush positions after densifying the trajectory."},
};

// Integer ceiling and floor of x clamped to [-1, n] (grid indices; avoids int overflow far off
// the canvas). Selects and roundings only, so that they vectorise inside row_spans.
[[gnu::always_inline]] inline int ceil_index(double x, int n) {
  const double top = static_cast<double>(n);
  return static_cast<int>(std::ceil(x < -1.0 ? -1.0 : top < x ? top : x));
}
[[gnu::always_inline]] inline int floor_index(double x, int n) {
  const double top = static_cast<double>(n);
  return static_cast<int>(std::floor(x < -1.0 ? -1.0 : top < x ? top : x));
}

// Longest trajectory segment the renderer densifies, in brush steps; a longer one is a data error.
constexpr double kMaxPiecesPerSegment = 1e6;

// Smallest eigenvalue given to a brush covariance (px^2): keeps degenerate (zero or rank-one)
// covariances invertible; such a brush covers practically no subsample.
constexpr double kMinVariance = 1e-12;

}  // namespace

// External linkage keeps the SIMD clones dispatched (inklearn/simd/clones.hpp).
namespace inklearn::brush_plugin {

/// The covered subsample columns [lo[q], hi[q]] of the ellipse a dx^2 + 2 b dy dx + d dy^2 <= 1
/// about (cx, cy) on the subsample rows at v[q], q < count (lo > hi: none), given slope = b / a,
/// inv_a = 1 / a and k2 = b^2 - a d: the interval mid -+ half with mid = cx - slope dy and half =
/// sqrt(a + k2 dy^2) / a, in columns of a grid `factor` times finer than the pixels, `cols` wide.
/// One pass over the rows that vectorises.
INKLEARN_SIMD_CLONES
void row_spans(const double* __restrict v, int count, double cx, double cy, double a, double k2, double slope,
               double inv_a, double factor, int cols, int* __restrict lo, int* __restrict hi) {
  for (int q = 0; q < count; ++q) {
    const double dy = v[q] - cy;
    const double disc = a + k2 * dy * dy;
    const double half = std::sqrt(disc < 0.0 ? 0.0 : disc) * inv_a, mid = cx - slope * dy;
    const double x_lo = mid - half, x_hi = mid + half;
    const double l = (x_lo + 0.5) * factor - 0.5, h = (x_hi + 0.5) * factor - 0.5;
    const int c_lo = std::max(0, ceil_index(l, cols)), c_hi = std::min(cols - 1, floor_index(h, cols));
    lo[q] = disc < 0.0 ? 1 : c_lo;
    hi[q] = disc < 0.0 ? 0 : c_hi;
  }
}

}  // namespace inklearn::brush_plugin

namespace {

using inklearn::brush_plugin::row_spans;

/// The supersampled coverage grid and the ellipse fill.
class Coverage {
 public:
  Coverage(int width, int height, int factor)
      : factor_(factor),
        cols_(width * factor),
        rows_(height * factor),
        cells_(static_cast<std::size_t>(cols_) * static_cast<std::size_t>(rows_), 0),
        row_v_(static_cast<std::size_t>(rows_)) {
    for (int r = 0; r < rows_; ++r) row_v_[static_cast<std::size_t>(r)] = (r + 0.5) / factor_ - 0.5;
  }

  /// Marks the subsamples inside { q : (q - centre)^T m^-1 (q - centre) <= 1 }.
  void fill(const Eigen::Vector2d& centre, const Eigen::Matrix2d& m) {
    const double det = m(0, 0) * m(1, 1) - m(0, 1) * m(0, 1);
    const double a = m(1, 1) / det, b = -m(0, 1) / det, d = m(0, 0) / det;  // m^-1 = [a b; b d]
    const double half_height = std::sqrt(m(1, 1));
    const double f = factor_;
    const int row_lo = std::max(0, ceil_index((centre[1] - half_height + 0.5) * f - 0.5, rows_));
    const int row_hi = std::min(rows_ - 1, floor_index((centre[1] + half_height + 0.5) * f - 0.5, rows_));
    // Row at offset dy: a dx^2 + 2 b dy dx + d dy^2 <= 1, i.e. dx in mid -+ half with
    // mid = -(b / a) dy and half = sqrt(a + (b^2 - a d) dy^2) / a.
    const double slope = b / a, inv_a = 1.0 / a, k2 = b * b - a * d;
    if (row_lo > row_hi) return;
    const auto count = static_cast<std::size_t>(row_hi - row_lo + 1);
    if (span_lo_.size() < count) span_lo_.resize(count), span_hi_.resize(count);
    row_spans(&row_v_[static_cast<std::size_t>(row_lo)], static_cast<int>(count), centre[0], centre[1], a, k2, slope,
              inv_a, f, cols_, span_lo_.data(), span_hi_.data());
    for (std::size_t q = 0; q < count; ++q) {
      const int c_lo = span_lo_[q], c_hi = span_hi_[q];
      if (c_lo > c_hi) continue;
      const int r = row_lo + static_cast<int>(q);
      row_lo_ = std::min(row_lo_, r), row_hi_ = std::max(row_hi_, r);
      col_lo_ = std::min(col_lo_, c_lo), col_hi_ = std::max(col_hi_, c_hi);
      std::memset(
          &cells_[static_cast<std::size_t>(r) * static_cast<std::size_t>(cols_) + static_cast<std::size_t>(c_lo)], 1,
          static_cast<std::size_t>(c_hi - c_lo + 1));
    }
  }

  /// 255 - 255 x covered fraction per pixel (only the pixels of the touched box are counted).
  inklearn::GrayImage to_image(int width, int height) const {
    inklearn::GrayImage img;
    img.width = width;
    img.height = height;
    img.pixels.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), 255);
    if (row_lo_ > row_hi_) return img;
    const int per_pixel = factor_ * factor_;
    const int col_lo = col_lo_ / factor_, col_hi = col_hi_ / factor_;
    std::vector<int> count(static_cast<std::size_t>(width));
    for (int row = row_lo_ / factor_; row <= row_hi_ / factor_; ++row) {
      std::fill(count.begin() + col_lo, count.begin() + col_hi + 1, 0);
      for (int sub = 0; sub < factor_; ++sub) {
        const std::uint8_t* line =
            &cells_[static_cast<std::size_t>(row * factor_ + sub) * static_cast<std::size_t>(cols_)];
        for (int col = col_lo; col <= col_hi; ++col) {
          count[static_cast<std::size_t>(col)] += covered(line + col * factor_);
        }
      }
      std::uint8_t* out = &img.pixels[static_cast<std::size_t>(row) * static_cast<std::size_t>(width)];
      for (int col = col_lo; col <= col_hi; ++col)
        out[col] =
            static_cast<std::uint8_t>(255 - (255 * count[static_cast<std::size_t>(col)] + per_pixel / 2) / per_pixel);
    }
    return img;
  }

 private:
  /// Covered subsamples among the `factor_` cells (0 or 1 each) starting at `cell`.
  int covered(const std::uint8_t* cell) const {
    if (factor_ == 4) {  // the common case: add the four bytes of one word at once
      std::uint32_t word;
      std::memcpy(&word, cell, sizeof word);
      return static_cast<int>((word * 0x01010101u) >> 24);
    }
    int n = 0;
    for (int i = 0; i < factor_; ++i) n += cell[i];
    return n;
  }

  int factor_;
  int cols_;
  int rows_;
  std::vector<std::uint8_t> cells_;
  std::vector<double> row_v_;           // v of each subsample row's centre, (r + 1/2) / factor - 1/2
  std::vector<int> span_lo_, span_hi_;  // one ellipse's covered columns per row (row_spans)
  // Touched box in subsamples (empty while row_lo_ > row_hi_).
  int row_lo_ = std::numeric_limits<int>::max(), row_hi_ = -1;
  int col_lo_ = std::numeric_limits<int>::max(), col_hi_ = -1;
};

/// k * Sigma made symmetric positive definite (negative eigenvalues from rounding clamped).
Eigen::Matrix2d brush_matrix(const Eigen::MatrixXd& sigma, double k) {
  Eigen::Matrix2d m = 0.5 * k * (sigma + sigma.transpose());
  const double det = m(0, 0) * m(1, 1) - m(0, 1) * m(0, 1);
  if (m(0, 0) < kMinVariance || m(1, 1) < kMinVariance || det < kMinVariance * kMinVariance) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es;
    es.computeDirect(m);
    const Eigen::Vector2d lambda = es.eigenvalues().cwiseMax(kMinVariance);
    m = es.eigenvectors() * lambda.asDiagonal() * es.eigenvectors().transpose();
  }
  return m;
}

class Brush final : public inklearn::Renderer {
 public:
  explicit Brush(const inklearn::Params& p)
      : scale_(p.number("scale")), antialias_(static_cast<int>(p.integer("antialias"))), step_(p.number("step")) {}

 protected:
  inklearn::GrayImage do_render(const inklearn::RenderRequest& request) const override {
    Coverage coverage(request.width, request.height, antialias_);
    for (const inklearn::Trajectory& stroke : request.strokes) {
      const Eigen::Index steps = stroke.steps();
      if (steps == 0) continue;
      Eigen::Vector2d p0 = stroke.position.row(0).transpose();
      Eigen::Matrix2d m0 = brush_matrix(stroke.covariance[0], scale_);
      coverage.fill(p0, m0);
      for (Eigen::Index j = 1; j < steps; ++j) {
        const Eigen::Vector2d p1 = stroke.position.row(j).transpose();
        const Eigen::Matrix2d m1 = brush_matrix(stroke.covariance[static_cast<std::size_t>(j)], scale_);
        const double pieces = std::ceil((p1 - p0).norm() / step_);
        if (pieces > kMaxPiecesPerSegment)
          throw inklearn::DataError("brush: trajectory points " + std::to_string(j - 1) + " and " + std::to_string(j) +
                                    " are " + std::to_string((p1 - p0).norm()) + " px apart; not a pen trajectory");
        for (int i = 1; i < static_cast<int>(pieces); ++i) {
          const double w = i / pieces;
          coverage.fill(p0 + w * (p1 - p0), (1.0 - w) * m0 + w * m1);
        }
        coverage.fill(p1, m1);
        p0 = p1;
        m0 = m1;
      }
    }
    return coverage.to_image(request.width, request.height);
  }

 private:
  double scale_;
  int antialias_;
  double step_;
};

inklearn::Plugin* create(const inklearn::Params& params) { return new Brush(params); }

const inklearn::PluginDescriptor kDescriptor{
    inklearn::kAbiVersion,
    inklearn::PluginKind::kRenderer,
    "brush",
    "1.0.0",
    "Brush-ellipse renderer: fills (q - x)^T (k Sigma)^-1 (q - x) <= 1 along each trajectory, optionally anti-aliased",
    INKLEARN_BUILD_ID,
    kParams,
    std::size(kParams),
    &create,
};

}  // namespace

INKLEARN_PLUGIN(kDescriptor)
