#pragma once
/// \file fft.hpp
/// 2-D discrete Fourier transforms on split-complex planes (separate real and imaginary
/// row-major arrays), numpy's conventions: forward e^{-2 pi i k n / N} unscaled, inverse
/// e^{+2 pi i k n / N} scaled by 1/N, frequency origin at [0, 0].
///
/// The result is returned TRANSPOSED: a rows x cols input gives the cols x rows transpose of its
/// DFT. That saves the transposition back; callers keep their filters in the transposed layout,
/// and a second transposed transform (e.g. the inverse) restores the natural layout.
/// Sides that are powers of two (from 4) use a radix-4 Stockham FFT run on blocks of columns
/// (vectorised, cache-resident): the first pass reads the input (times the filter) directly, the
/// first transform writes its blocks transposed, the last pass of the second writes the output.
/// Other sizes go through cv::dft. Both precisions run the same code: T is double or float (the
/// float transform, twiddles rounded from double, has half the memory traffic and twice the SIMD
/// lanes; its relative error is ~1e-7 of the signal's norm instead of ~1e-16).
#include <vector>

namespace inklearn::iqa {

/// Transposed 2-D DFT of the rows x cols planes (re, im), each value first multiplied by
/// `filter` (rows x cols, or null), into (out_re, out_im), cols x rows. The output may be the
/// input (in place).
/// T is double or float.
template <class T>
void dft2_transposed(const T* re, const T* im, const T* filter, int rows, int cols, bool inverse, T* out_re, T* out_im);

/// In-place transposed 2-D DFT of the rows x cols planes (re, im); afterwards they hold
/// cols x rows values.
template <class T>
void dft2_transposed(std::vector<T>& re, std::vector<T>& im, int rows, int cols, bool inverse);

}  // namespace inklearn::iqa
