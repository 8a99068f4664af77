#pragma once
// Thinning of binary ink masks to one-pixel skeletons (package "thinning", README.md).
#include <cstddef>
#include <cstdint>

namespace inklearn::thinning {

/// The two classic parallel thinning algorithms, each two sub-iterations per pass.
enum class Method {
  ZhangSuen,  ///< T. Y. Zhang and C. Y. Suen, CACM 27(3), 1984
  GuoHall,    ///< Z. Guo and R. W. Hall, CACM 32(3), 1989
};

/// Thins the `rows` x `cols` 8-bit mask at `pixels` (row r starts at pixels + r * stride) in place.
/// A sample of 128 or more is ink (as OpenCV's division by 255, rounded); the result is 255 on the
/// skeleton and 0 elsewhere. Each sub-iteration marks, from the image as it was when it began,
/// every interior ink pixel that its rule deletes and then deletes them all; passes repeat until one
/// deletes nothing. Pixels of the first and last row and column are never deleted (they take part
/// as neighbours), exactly as in OpenCV ximgproc's `thinning`, whose result this reproduces to the
/// pixel. Cost: one pass over the ink per sub-iteration, through a 256-entry table of the rule.
void thin(std::uint8_t* pixels, int rows, int cols, std::ptrdiff_t stride, Method method);

}  // namespace inklearn::thinning
