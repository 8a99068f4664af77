#pragma once
/// \file glyph.hpp
/// Character outlines in the format of the npm package hanzi-writer-data: parsing, flattening of
/// the SVG stroke paths to polygons, the map from the 1024-unit em box to image pixels,
/// point-in-outline and distance tests, and an anti-aliased rasteriser. Pure C++ and Eigen.
///
/// Coordinate frames:
/// - em: the data's 1024 x 1024 box, y up; its upper-left corner is (0, 900), its lower-right
///   corner (1024, -124), as Make Me a Hanzi's SVG transform scale(1, -1) translate(0, -900)
///   (docs/stroke-extraction.md, "Coordinates").
/// - image: continuous pixel coordinates (u right, v down); pixel (col, row) covers
///   [col, col+1) x [row, row+1), so its centre is (col + 0.5, row + 0.5). Outlines and medians of
///   a PixelGlyph are in this frame.
/// - sample: the frame of StrokeSet (method.md §0), u = col and v = row of a pixel, i.e. the image
///   frame shifted by -0.5 (to_sample_frame()).
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "inklearn/core/types.hpp"

namespace inklearn::glyph {

inline constexpr double kEmSize = 1024.0;  ///< width and height of the em box
inline constexpr double kEmTop = 900.0;    ///< y of the em box's top edge (y points up)
/// Most strokes a character document may have (the most complex CJK characters have about 60):
/// a document with more is refused rather than learnt stroke by stroke for hours.
inline constexpr std::size_t kMaxStrokes = 128;
/// Largest coordinate magnitude (em units) a path or median may use: 100 em boxes. Farther points
/// are corrupt data, and flattening their curves to pixel tolerance would take very long.
inline constexpr double kMaxCoordinate = 102400.0;

/// One command of an SVG path, absolute coordinates. `points` holds the control points followed
/// by the end point: 1 used for kMove/kLine, 2 for kQuad, 3 for kCubic, 0 for kClose.
struct PathCommand {
  enum class Op { kMove, kLine, kQuad, kCubic, kClose };
  Op op = Op::kMove;
  std::array<Eigen::Vector2d, 3> points{Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
};
using Path = std::vector<PathCommand>;

/// A character document: per stroke, in writing order, its outline and its median (M x 2 polyline
/// from the stroke's start to its end, M >= 2), both in em units.
struct Glyph {
  std::vector<Path> strokes;
  std::vector<Eigen::MatrixXd> medians;
  std::vector<int> radical_strokes;  ///< `radStrokes` (0-based stroke indices), empty when absent
};

/// Parses an SVG path string of absolute M/L/Q/C/Z commands (the subset the data uses; repeated
/// coordinate pairs after a command letter continue that command, as SVG allows).
/// \throws DataError naming `where`, the offset and the problem (unknown or relative command,
/// missing numbers, a path not starting with M).
Path parse_svg_path(const std::string& d, const std::string& where = "path");

/// Parses a hanzi-writer-data document ({"strokes": [...], "medians": [...], "radStrokes": [...]}).
/// \throws DataError naming `source` for missing or mistyped keys, bad paths, a median with
/// fewer than 2 points, non-finite numbers, a stroke/median count mismatch, or more than
/// kMaxStrokes strokes.
Glyph parse_glyph(const nlohmann::json& doc, const std::string& source = "glyph");

/// Reads and parses a document file. \throws DataError when it cannot be read or parsed.
Glyph load_glyph(const std::filesystem::path& file);

/// The affine map from the em box to the image frame of a width x height image:
/// u = x * width / 1024, v = (900 - y) * height / 1024.
struct EmTransform {
  double scale_u = 1.0;
  double scale_v = 1.0;

  static EmTransform for_image(int width, int height) { return {width / kEmSize, height / kEmSize}; }
  Eigen::Vector2d operator()(const Eigen::Vector2d& em) const {
    return {em.x() * scale_u, (kEmTop - em.y()) * scale_v};
  }
};

/// A closed polygon, N x 2 (u, v), image frame; the edge from the last vertex back to the first
/// is implied.
using Contour = Eigen::Matrix<double, Eigen::Dynamic, 2>;

/// The outline of one stroke: its closed contours and their bounding box.
struct Outline {
  std::vector<Contour> contours;
  Eigen::AlignedBox2d bounds;
};

enum class FillRule { kNonZero, kEvenOdd };

/// Flattens `path` to polygons in the image frame: each subpath becomes one contour; quadratic and
/// cubic Béziers are subdivided adaptively until every piece deviates from its chord by at most
/// `tolerance` pixels. Consecutive duplicate vertices are dropped; contours with fewer than
/// 3 vertices are dropped.
Outline flatten(const Path& path, const EmTransform& transform, double tolerance = 0.02);

/// A glyph mapped to an image: flattened outlines and medians (M x 2) in the image frame.
struct PixelGlyph {
  int width = 0;
  int height = 0;
  std::vector<Outline> outlines;
  std::vector<Eigen::MatrixXd> medians;
};

/// Maps `glyph` to a width x height image (EmTransform::for_image) and flattens its outlines.
/// \throws DataError for a non-positive size.
PixelGlyph to_pixels(const Glyph& glyph, int width, int height, double tolerance = 0.02);

/// Shifts image-frame points (rows of an M x 2 matrix) into the sample frame (-0.5 on both axes).
Eigen::MatrixXd to_sample_frame(const Eigen::MatrixXd& image_points);

/// Winding number of `outline` around `p`: the signed count of edges crossing the ray from `p`
/// towards +u (the sign follows the edge's direction). The fill rules look only at whether it is
/// zero (non-zero rule) or odd (even-odd rule).
int winding_number(const Outline& outline, const Eigen::Vector2d& p);

/// True when `p` (image frame) lies inside `outline` under `rule`.
bool contains(const Outline& outline, const Eigen::Vector2d& p, FillRule rule = FillRule::kNonZero);

/// Euclidean distance from `p` to the nearest edge of `outline` (0 on the boundary; not signed).
double distance_to_outline(const Outline& outline, const Eigen::Vector2d& p);

/// Euclidean distance from `p` to the polyline whose vertices are the rows of `polyline`
/// (M x 2, M >= 1).
double distance_to_polyline(const Eigen::MatrixXd& polyline, const Eigen::Vector2d& p);

/// Pixel-centre mask of `outline` on a width x height grid: element row * width + col is 1 when
/// (col + 0.5, row + 0.5) is inside under `rule` (the same test as contains(), done by scanlines).
std::vector<std::uint8_t> inside_mask(const Outline& outline, int width, int height,
                                      FillRule rule = FillRule::kNonZero);

/// Anti-aliasing of the rasteriser: each pixel row is sampled on `subsamples` evenly spaced
/// scanlines, and each scanline's spans are integrated exactly along the row, so the coverage is
/// the exact area up to the vertical sampling (error <= 1 / subsamples of a pixel per edge).
struct RasterOptions {
  int subsamples = 16;
  FillRule rule = FillRule::kNonZero;
};

/// Coverage in [0, 1] of `outline` per pixel of a width x height grid (row-major).
std::vector<float> coverage(const Outline& outline, int width, int height, const RasterOptions& options = {});

/// Renders every stroke as opaque ink composited over the previous ones (alpha
/// a = c + a (1 - c) per stroke, as an A8 surface filled stroke by stroke) and returns
/// 255 - round(255 a) (an 8-bit alpha, halves rounded up): ink 0, paper 255. \throws DataError for subsamples < 1.
GrayImage rasterise(const PixelGlyph& glyph, const RasterOptions& options = {});

/// Intersection over union of the ink (gray < threshold) of two images of the same size; 1 when
/// neither has ink. \throws DataError when the sizes differ.
double ink_iou(const GrayImage& a, const GrayImage& b, int threshold = 128);

}  // namespace inklearn::glyph
