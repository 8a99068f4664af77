#pragma once
/// \file otsu.hpp
/// Otsu's threshold of an 8-bit image, for telling ink from paper.
#include "inklearn/core/types.hpp"

namespace inklearn::hanzi_strokes {

/// The threshold t that maximises the between-class variance of {gray < t} and {gray >= t}, so ink
/// is gray < t. An image with a single gray level has no split; then 128 is returned.
int otsu_threshold(const GrayImage& image);

}  // namespace inklearn::hanzi_strokes
