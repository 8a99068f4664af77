#pragma once
/// \file registration.hpp
/// Registers a character's prior (its hanzi-writer-data outlines and medians) to an image of the
/// character written by someone else (another font, a scan, a binarised photograph) and labels
/// every ink pixel with its stroke. The prior supplies what the image lacks: stroke order and
/// direction (each registered median keeps the prior's start-to-end order).
///
/// Method (docs in libs/registration/README.md, figures in bench/register/README.md):
/// 1. points: the image's ink skeleton (Zhang-Suen thinning) subsampled on a grid to about
///    `image_points` samples; the prior's medians (placed in the image by EmTransform) resampled
///    by arc length to about `prior_points` samples;
/// 2. global: a moment start (centroids and spreads of the two point sets), then affine CPD;
/// 3. non-rigid: CPD with a Gaussian displacement field on `control_points` control points;
/// 4. per stroke: a translation of each stroke by a few EM steps in which the strokes compete for
///    the image points (strokes of a hand move independently); off by default (stroke_iterations);
/// 5. labels: the prior's outlines are carried by the same warp; an ink pixel inside exactly one
///    registered outline gets that stroke, one inside several or none the stroke of the nearest
///    registered median (none: only within `max_distance_factor` stroke half-widths, otherwise
///    it is unexplained ink).
/// Frames: image frame of glyph.hpp (u right, v down, pixel centres at +0.5).
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "inklearn/core/types.hpp"
#include "inklearn/glyph/glyph.hpp"
#include "inklearn/registration/cpd.hpp"

namespace inklearn::registration {

inline constexpr int kPaper = -1;        ///< label of a paper pixel
inline constexpr int kUnexplained = -2;  ///< label of an ink pixel that no stroke explains

struct Options {
  int ink_threshold = 128;      ///< a pixel is ink when its gray value is below this
  double min_ink_share = 1e-3;  ///< fewer ink pixels than this share: "no ink" (DataError)
  double max_ink_share = 0.6;   ///< more: "mostly ink", not a character (DataError)
  int image_points = 260;       ///< target number of skeleton samples
  int prior_points = 180;       ///< target number of median samples
  CpdOptions affine{0.1, 50, 1e-4, 1e-8};
  /// beta is in units of the image's longer side.
  NonrigidOptions nonrigid{{0.1, 40, 1e-4, 1.5e-5}, 0.2, 1.0, 1e-3};
  bool use_nonrigid = true;  ///< false: the global (affine) step alone, then step 4
  int control_points = 48;
  /// Per-stroke translation steps (0: step 4 off). Off by default: after the non-rigid step it
  /// changed nothing measurable on the synthetic sets (it does help after the affine step alone).
  int stroke_iterations = 0;
  double max_distance_factor = 2.5;  ///< reach of a median for ink outside every outline
  double median_spacing = 2.0;       ///< px between the points of a returned median
  double max_anisotropy = 1.6;       ///< largest ratio of the global map's singular values
  /// Below this confidence (Confidence::score) a caller refuses: the prior does not describe
  /// the image (e.g. another character's prior). Chosen by measurement on 60 characters
  /// (bench/register/README.md): right priors at moderate deformation all score above it, LXGW
  /// WenKai renderings 98 %, wrong characters' priors 3 %.
  double min_confidence = 0.72;
};

struct Confidence {
  double ink_explained = 0;          ///< share of ink pixels labelled with a stroke (1 - unexplained)
  double median_on_ink = 0;          ///< share of registered median points on (or next to) ink
  double ink_in_outlines = 0;        ///< share of ink pixels inside a registered outline
  double outlines_on_ink = 0;        ///< share of the registered outlines' area that is ink
  double weakest_stroke_on_ink = 0;  ///< the smallest such share of one stroke
  double global_on_ink = 0;          ///< share of the prior's points on ink after the global step alone
  double displacement_px = 0;        ///< RMS move of the prior's points by steps 3 and 4
  /// min(median_on_ink, (ink_in_outlines + outlines_on_ink) / 2): the medians must lie on ink,
  /// and the registered outlines must cover the ink and be covered by it.
  double score = 0;
};

/// Wall-clock milliseconds per step.
struct Timings {
  double points_ms = 0;
  double global_ms = 0;
  double nonrigid_ms = 0;
  double strokes_ms = 0;
  double labels_ms = 0;
  double total_ms = 0;
};

struct Result {
  int width = 0;
  int height = 0;
  /// Per stroke in writing order: the registered median (image frame, start to end, points
  /// about `median_spacing` px apart).
  std::vector<Eigen::MatrixXd> medians;
  /// Per stroke: the prior's outline carried by the same warp (image frame).
  std::vector<glyph::Outline> outlines;
  /// Row-major, width * height: stroke index, kPaper or kUnexplained.
  std::vector<int> labels;
  std::vector<int> stroke_pixels;  ///< per stroke: ink pixels labelled with it
  Confidence confidence;
  bool accepted = false;  ///< confidence.score >= Options::min_confidence
  Timings timings;
  int affine_iterations = 0;
  int nonrigid_iterations = 0;
};

/// Registers `prior` to `image` (see the file comment).
/// \throws DataError when the prior has no stroke or a median with fewer than 2 points, the
/// image is empty, has no ink, or is mostly ink; or options are invalid.
Result register_prior(const glyph::Glyph& prior, const GrayImage& image, const Options& options = {});

/// \throws DataError saying the prior does not match the image (with both confidence shares and
/// the threshold) when `result` was not accepted.
void require_accepted(const Result& result, const Options& options = {});

}  // namespace inklearn::registration
