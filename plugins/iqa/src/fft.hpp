#pragma once
/// \file fft.hpp
/// 2-D discrete Fourier transforms on split-complex planes (separate real and imaginary
/// row-major arrays), numpy's conventions: forward e^{-2 pi i k n / N} unscaled, inverse
/// e^{+2 pi i k n / N} scaled by 1/N, frequency origin at [0, 0].
///
/// The result is returned TRANSPOSED: a rows x cols input gives the cols x rows transpose of its
/// DFT. That saves the transposition back; callers keep their filters in the transposed layout,
/// and a second transposed transform (e.g. the inverse) restores the natural layout.
/// Sides that are powers of two use a radix-4 Stockham FFT run on blocks of columns (vectorised,
/// cache-resident); other sizes go through cv::dft.
#include <vector>

namespace inklearn::iqa {

/// In-place transposed 2-D DFT of the rows x cols planes (re, im); afterwards they hold
/// cols x rows values. The vectors may be swapped with internal buffers (same sizes).
void dft2_transposed(std::vector<double>& re, std::vector<double>& im, int rows, int cols, bool inverse);

/// Transposes a rows x cols plane into `out` (resized to cols x rows).
void transpose_plane(const std::vector<double>& in, int rows, int cols, std::vector<double>& out);

}  // namespace inklearn::iqa
