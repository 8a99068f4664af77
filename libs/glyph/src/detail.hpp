#pragma once
// Internals of the glyph package shared by its source files (parse.cpp, outline.cpp, raster.cpp).
#include <string>

#include "inklearn/core/errors.hpp"

namespace inklearn::glyph::detail {

inline void check_size(int width, int height, const char* what) {
  if (width <= 0 || height <= 0)
    throw DataError(std::string(what) + ": image size " + std::to_string(width) + "x" + std::to_string(height) +
                    " must be positive");
}

}  // namespace inklearn::glyph::detail
