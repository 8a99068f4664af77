#pragma once
/// \file synth.hpp
/// Test images for registration, made from a character's prior at test or bench time:
/// - another_hand(): the prior's outlines and medians moved by random smooth deformations (as
///   another hand would write the character), rendered with glyph::rasterise, with the per-pixel
///   stroke labels and the deformed medians as ground truth. Deterministic from the seed.
/// - render_font(): the character set in a font (e.g. LXGW WenKai, independent of the prior;
///   AR PL UKai / KaitiM are not: hanzi-writer-data derives from them) at a random placement and
///   size. Only the image: a font has no stroke labels.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "inklearn/core/types.hpp"
#include "inklearn/glyph/glyph.hpp"

namespace inklearn::registration {

/// The deformations at strength 1 ("moderate"); `strength` scales every one of them (0: the
/// prior itself, 2: twice as far from it).
struct DeformOptions {
  double strength = 1.0;
  double scale_min = 0.85;  ///< global scale drawn in [scale_min, scale_max]
  double scale_max = 1.05;
  double rotation_deg = 6.0;      ///< global rotation drawn in +-rotation_deg
  double translation = 40.0;      ///< em units, global shift drawn in +-translation per axis
  double field_amplitude = 35.0;  ///< em units, RMS length of the smooth displacement field
  double stroke_shift = 12.0;     ///< em units, RMS length of each stroke's own shift
  double width_change = 0.25;     ///< each stroke's width scaled by 1 + U(-w, w) about its median
  int image_size = 256;
};

struct Sample {
  GrayImage image;                       ///< rendered deformed prior (0 ink, 255 paper)
  std::vector<int> labels;               ///< per pixel: true stroke of ink (gray < 128), else -1
  std::vector<Eigen::MatrixXd> medians;  ///< deformed medians, image frame
  glyph::Glyph deformed;                 ///< the deformed document (em units)
};

/// A deformed rendering of `prior` (see the file comment). Ink pixels get the stroke whose
/// deformed outline contains the pixel centre (several: the one with the nearest median; none,
/// at anti-aliased edges: the nearest outline). \throws DataError for an image_size < 16 or
/// bad ranges.
Sample another_hand(const glyph::Glyph& prior, std::uint64_t seed, const DeformOptions& options = {});

struct FontOptions {
  int image_size = 256;
  double size_min = 0.70;  ///< font height drawn in [size_min, size_max] of the image side
  double size_max = 0.92;
  double offset = 0.06;  ///< centre shifted by up to this share of the image side per axis
};

/// `text` (one character, UTF-8) rendered black on white with `font` at a placement and size
/// drawn from `seed`. \throws DataError when the font cannot be loaded or draws no ink.
GrayImage render_font(const std::string& text, const std::filesystem::path& font, std::uint64_t seed,
                      const FontOptions& options = {});

/// The LXGW WenKai Regular font file of Debian's fonts-lxgw-wenkai.
/// \throws DataError naming the package when it is not installed.
std::filesystem::path lxgw_wenkai_font();

}  // namespace inklearn::registration
