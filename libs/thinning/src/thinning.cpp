// Zhang-Suen and Guo-Hall thinning (thinning.hpp).
#include "inklearn/thinning/thinning.hpp"

#include <array>
#include <vector>

namespace inklearn::thinning {
namespace {

// Neighbour bits of a pixel, named as in both papers: P2 above, then clockwise to P9 above left.
enum : unsigned { P2 = 1u, P3 = 2u, P4 = 4u, P5 = 8u, P6 = 16u, P7 = 32u, P8 = 64u, P9 = 128u };

// Whether sub-iteration `step` (0 or 1) deletes an ink pixel whose neighbourhood is `code`.
bool deletes(Method method, int step, unsigned code) {
  const int p2 = (code & P2) != 0, p3 = (code & P3) != 0, p4 = (code & P4) != 0, p5 = (code & P5) != 0;
  const int p6 = (code & P6) != 0, p7 = (code & P7) != 0, p8 = (code & P8) != 0, p9 = (code & P9) != 0;
  if (method == Method::ZhangSuen) {
    // A: 0 -> 1 transitions around the ring; B: ink neighbours.
    const int a = (!p2 && p3) + (!p3 && p4) + (!p4 && p5) + (!p5 && p6) + (!p6 && p7) + (!p7 && p8) + (!p8 && p9) +
                  (!p9 && p2);
    const int b = p2 + p3 + p4 + p5 + p6 + p7 + p8 + p9;
    const int m1 = step == 0 ? p2 * p4 * p6 : p2 * p4 * p8;
    const int m2 = step == 0 ? p4 * p6 * p8 : p2 * p6 * p8;
    return a == 1 && b >= 2 && b <= 6 && m1 == 0 && m2 == 0;
  }
  // Guo-Hall: C counts 8-connected ink components around the pixel; N is the smaller of the two
  // pair counts; m excludes one side of the pixel per sub-iteration.
  const int c = ((1 - p2) & (p3 | p4)) + ((1 - p4) & (p5 | p6)) + ((1 - p6) & (p7 | p8)) + ((1 - p8) & (p9 | p2));
  const int n1 = (p9 | p2) + (p3 | p4) + (p5 | p6) + (p7 | p8);
  const int n2 = (p2 | p3) + (p4 | p5) + (p6 | p7) + (p8 | p9);
  const int n = n1 < n2 ? n1 : n2;
  const int m = step == 0 ? ((p6 | p7 | (1 - p9)) & p8) : ((p2 | p3 | (1 - p5)) & p4);
  return c == 1 && n >= 2 && n <= 3 && m == 0;
}

using Table = std::array<bool, 256>;

const std::array<Table, 2>& tables(Method method) {
  static const auto make = [](Method m) {
    std::array<Table, 2> t{};
    for (int step = 0; step < 2; ++step)
      for (unsigned code = 0; code < 256; ++code) t[static_cast<std::size_t>(step)][code] = deletes(m, step, code);
    return t;
  };
  static const std::array<Table, 2> zhang_suen = make(Method::ZhangSuen), guo_hall = make(Method::GuoHall);
  return method == Method::ZhangSuen ? zhang_suen : guo_hall;
}

}  // namespace

void thin(std::uint8_t* pixels, int rows, int cols, std::ptrdiff_t stride, Method method) {
  if (rows <= 0 || cols <= 0) return;
  // The mask as 0/1, contiguous. Only interior pixels are ever deleted, so every neighbour of a
  // live pixel is inside the image.
  const std::ptrdiff_t w = cols;
  std::vector<std::uint8_t> ink(static_cast<std::size_t>(w * rows), 0);
  std::vector<std::ptrdiff_t> live;  // interior ink pixels (indices into `ink`) not yet deleted
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const std::ptrdiff_t i = r * w + c;
      ink[static_cast<std::size_t>(i)] = pixels[r * stride + c] >= 128;
      if (ink[static_cast<std::size_t>(i)] && r > 0 && r < rows - 1 && c > 0 && c < cols - 1) live.push_back(i);
    }
  const auto& table = tables(method);
  const std::uint8_t* p = ink.data();
  std::vector<std::ptrdiff_t> marked;
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t step = 0; step < 2; ++step) {
      marked.clear();
      std::size_t kept = 0;
      for (const std::ptrdiff_t i : live) {
        const unsigned code = p[i - w] * P2 | p[i - w + 1] * P3 | p[i + 1] * P4 | p[i + w + 1] * P5 | p[i + w] * P6 |
                              p[i + w - 1] * P7 | p[i - 1] * P8 | p[i - w - 1] * P9;
        if (table[step][code])
          marked.push_back(i);
        else
          live[kept++] = i;
      }
      live.resize(kept);
      for (const std::ptrdiff_t i : marked) ink[static_cast<std::size_t>(i)] = 0;
      changed = changed || !marked.empty();
    }
  }
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c)
      pixels[r * stride + c] = ink[static_cast<std::size_t>(r * w + c)] ? 255 : 0;
}

}  // namespace inklearn::thinning
