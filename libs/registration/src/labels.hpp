#pragma once
// Stroke labels of the ink pixels from the registered outlines and medians (see
// registration.hpp, step 5).
#include <vector>

#include <Eigen/Core>

#include "inklearn/glyph/glyph.hpp"
#include "points.hpp"

namespace inklearn::registration::detail {

struct Labelling {
  std::vector<int> labels;         ///< per pixel: stroke, kPaper or kUnexplained
  std::vector<int> stroke_pixels;  ///< per stroke: ink pixels labelled with it
  int explained = 0;               ///< ink pixels with a stroke
  int inside_ink = 0;              ///< ink pixels inside at least one outline
  int inside = 0;                  ///< pixels inside at least one outline
};

/// Labels the ink of `ink` by the registered `outlines` and dense `medians` (image frame): inside
/// one outline -> that stroke; inside several -> the nearest of their medians; inside none -> the
/// nearest median within `max_distance` px, else kUnexplained.
Labelling label_ink(const Ink& ink, const std::vector<glyph::Outline>& outlines,
                    const std::vector<Eigen::MatrixXd>& medians, double max_distance);

}  // namespace inklearn::registration::detail
