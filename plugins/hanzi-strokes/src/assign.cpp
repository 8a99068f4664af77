#include "assign.hpp"

#include <limits>

namespace inklearn::hanzi_strokes {

Assignment assign_pixels(const glyph::PixelGlyph& glyph, const std::vector<std::uint8_t>& ink, double rim_tolerance) {
  const int w = glyph.width, h = glyph.height;
  const std::size_t n_strokes = glyph.outlines.size();
  std::vector<std::vector<std::uint8_t>> masks;
  masks.reserve(n_strokes);
  for (const glyph::Outline& o : glyph.outlines) masks.push_back(glyph::inside_mask(o, w, h));

  Assignment a;
  a.strokes.resize(n_strokes);
  std::vector<std::size_t> holders;
  for (int row = 0; row < h; ++row) {
    for (int col = 0; col < w; ++col) {
      const std::size_t i = static_cast<std::size_t>(row) * static_cast<std::size_t>(w) + static_cast<std::size_t>(col);
      holders.clear();
      for (std::size_t s = 0; s < n_strokes; ++s)
        if (masks[s][i]) holders.push_back(s);
      const bool is_ink = ink[i] != 0;
      if (!holders.empty()) {
        ++a.outline_area;
        a.outline_ink += is_ink;
      }
      if (!is_ink) continue;
      ++a.ink;
      const Eigen::Vector2d centre(col + 0.5, row + 0.5);
      std::size_t best = n_strokes;
      double best_d = std::numeric_limits<double>::infinity();
      if (holders.size() == 1) {
        best = holders.front();
      } else if (holders.size() > 1) {
        for (std::size_t s : holders) {
          const double d = glyph::distance_to_polyline(glyph.medians[s], centre);
          if (d < best_d) {
            best_d = d;
            best = s;
          }
        }
      } else {
        for (std::size_t s = 0; s < n_strokes; ++s) {
          const glyph::Outline& o = glyph.outlines[s];
          if (o.contours.empty() || o.bounds.exteriorDistance(centre) > rim_tolerance) continue;
          const double d = glyph::distance_to_outline(o, centre);
          if (d <= rim_tolerance && d < best_d) {
            best_d = d;
            best = s;
          }
        }
      }
      if (best == n_strokes) {
        ++a.dropped;
        continue;
      }
      (holders.empty() ? a.rim : a.inside) += 1;
      a.strokes[best].emplace_back(col, row);
    }
  }
  return a;
}

}  // namespace inklearn::hanzi_strokes
