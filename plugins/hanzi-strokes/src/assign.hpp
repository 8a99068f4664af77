#pragma once
/// \file assign.hpp
/// Assignment of ink pixels to the strokes of a glyph: a pixel goes to the stroke whose outline
/// holds its centre (several: the one with the nearer median); a pixel outside every outline (the
/// anti-aliased rim, or ink the data does not explain) goes to the nearest outline within a
/// tolerance, or is dropped.
#include <cstdint>
#include <vector>

#include "inklearn/glyph/glyph.hpp"

namespace inklearn::hanzi_strokes {

/// Ink pixels of one stroke, as (col, row) pairs in row-major order.
using PixelList = std::vector<std::pair<int, int>>;

struct Assignment {
  std::vector<PixelList> strokes;  ///< per stroke of the glyph
  std::size_t ink = 0;             ///< ink pixels in the image
  std::size_t inside = 0;          ///< ink pixels inside at least one outline
  std::size_t rim = 0;             ///< ink pixels outside every outline, assigned within the tolerance
  std::size_t dropped = 0;         ///< ink pixels farther than the tolerance from every outline
  std::size_t outline_area = 0;    ///< pixels whose centre is inside at least one outline
  std::size_t outline_ink = 0;     ///< of those, the ink pixels
};

/// \param ink row-major mask (1 = ink) of glyph.width x glyph.height pixels.
/// \param rim_tolerance largest distance (pixels) from a pixel centre to an outline for a rim pixel.
Assignment assign_pixels(const glyph::PixelGlyph& glyph, const std::vector<std::uint8_t>& ink, double rim_tolerance);

}  // namespace inklearn::hanzi_strokes
