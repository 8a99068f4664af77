#include "steerable_pyramid.hpp"

#include <opencv2/core.hpp>

#include "image_ops.hpp"
#include "inklearn/simd/clones.hpp"

namespace inklearn::iqa {
namespace {

/// An N x N correlation kernel (row i, column j), a compile-time constant so that the filters
/// below are unrolled with their taps folded in (zero taps vanish).
template <int N>
struct Taps {
  double w[N][N];
};

// Filter taps of sp5Filters.m (matlabPyrTools), as published there to 8 decimals.

/// lo0filt, 5x5 (symmetric).
constexpr Taps<5> kLo0 = {{{0.00341614, -0.01551246, -0.03848215, -0.01551246, 0.00341614},
                           {-0.01551246, 0.05586982, 0.15925570, 0.05586982, -0.01551246},
                           {-0.03848215, 0.15925570, 0.40304148, 0.15925570, -0.03848215},
                           {-0.01551246, 0.05586982, 0.15925570, 0.05586982, -0.01551246},
                           {0.00341614, -0.01551246, -0.03848215, -0.01551246, 0.00341614}}};

/// lofilt / 2, 9x9 (symmetric); sp5Filters defines lofilt = 2 * this table.
constexpr Taps<9> kLoHalf = {
    {{0.00085404, -0.00244917, -0.00387812, -0.00944432, -0.00962054, -0.00944432, -0.00387812, -0.00244917,
      0.00085404},
     {-0.00244917, -0.00523281, -0.00661117, 0.00410600, 0.01002988, 0.00410600, -0.00661117, -0.00523281, -0.00244917},
     {-0.00387812, -0.00661117, 0.01396746, 0.03277038, 0.03981393, 0.03277038, 0.01396746, -0.00661117, -0.00387812},
     {-0.00944432, 0.00410600, 0.03277038, 0.06426333, 0.08169618, 0.06426333, 0.03277038, 0.00410600, -0.00944432},
     {-0.00962054, 0.01002988, 0.03981393, 0.08169618, 0.10096540, 0.08169618, 0.03981393, 0.01002988, -0.00962054},
     {-0.00944432, 0.00410600, 0.03277038, 0.06426333, 0.08169618, 0.06426333, 0.03277038, 0.00410600, -0.00944432},
     {-0.00387812, -0.00661117, 0.01396746, 0.03277038, 0.03981393, 0.03277038, 0.01396746, -0.00661117, -0.00387812},
     {-0.00244917, -0.00523281, -0.00661117, 0.00410600, 0.01002988, 0.00410600, -0.00661117, -0.00523281, -0.00244917},
     {0.00085404, -0.00244917, -0.00387812, -0.00944432, -0.00962054, -0.00944432, -0.00387812, -0.00244917,
      0.00085404}}};

/// Column 1 of bfilts read as a 7x7 correlation kernel (MATLAB reshape(bfilts(:,1), 7, 7)).
constexpr Taps<7> kBand1 = {{{0.00277643, -0.00986904, -0.01021852, 0.0, 0.01021852, 0.00986904, -0.00277643},
                             {0.00496194, -0.00893064, -0.03075356, 0.0, 0.03075356, 0.00893064, -0.00496194},
                             {0.01026699, 0.01189859, -0.08226445, 0.0, 0.08226445, -0.01189859, -0.01026699},
                             {0.01455399, 0.02755155, -0.11732297, 0.0, 0.11732297, -0.02755155, -0.01455399},
                             {0.01026699, 0.01189859, -0.08226445, 0.0, 0.08226445, -0.01189859, -0.01026699},
                             {0.00496194, -0.00893064, -0.03075356, 0.0, 0.03075356, 0.00893064, -0.00496194},
                             {0.00277643, -0.00986904, -0.01021852, 0.0, 0.01021852, 0.00986904, -0.00277643}}};

template <int N>
constexpr Taps<N> scaled(const Taps<N>& k, double factor) {
  Taps<N> r{};
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) r.w[i][j] = factor * k.w[i][j];
  return r;
}
template <int N>
constexpr Taps<N> negated_transpose(const Taps<N>& k) {
  Taps<N> r{};
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) r.w[i][j] = -k.w[j][i];
  return r;
}

constexpr Taps<9> kLo = scaled(kLoHalf, 2.0);
/// Column 4 of bfilts is exactly minus the transpose of column 1.
constexpr Taps<7> kBand4 = negated_transpose(kBand1);

/// Widest kernel radius: every level is padded by it once and each filter reads its own margin.
constexpr int kPad = 4;

/// out(y, x) = sum_ij K(i, j) p(Step y + i + off, Step x + j + off), p = the plane padded by kPad,
/// off = kPad - N / 2; the taps are summed in row-major order from 0 (as corrDn). For Step 2,
/// `even` / `odd` hold p's even / odd columns, so that every load is contiguous.
template <int N, const Taps<N>& K, int Step>
[[gnu::always_inline]] inline void correlate(const cv::Mat& even, const cv::Mat& odd, cv::Mat& out) {
  constexpr int off = kPad - N / 2;
  for (int y = 0; y < out.rows; ++y) {
    const double* ev[N];
    const double* od[N];
    for (int i = 0; i < N; ++i) {
      ev[i] = even.ptr<double>(Step * y + i + off);
      od[i] = Step == 1 ? ev[i] : odd.ptr<double>(Step * y + i + off);
    }
    double* o = out.ptr<double>(y);
#pragma GCC ivdep
    for (int x = 0; x < out.cols; ++x) {
      double s = 0.0;
#pragma GCC unroll 9
      for (int i = 0; i < N; ++i)
#pragma GCC unroll 9
        for (int j = 0; j < N; ++j) {
          if (K.w[i][j] == 0.0) continue;
          const int c = j + off;
          const double* src = Step == 1 ? ev[i] + c : (c % 2 == 0 ? ev[i] : od[i]) + c / 2;
          s += K.w[i][j] * src[x];
        }
      o[x] = s;
    }
  }
}

/// `src` reflected about its edge pixels by kPad (reflect1), into a per-thread buffer.
cv::Mat padded(const cv::Mat& src, std::vector<double>& buffer) {
  cv::Mat p = plane(buffer, src.rows + 2 * kPad, src.cols + 2 * kPad);
  cv::copyMakeBorder(src, p, kPad, kPad, kPad, kPad, cv::BORDER_REFLECT_101);
  return p;
}

}  // namespace

// External linkage keeps the SIMD clones dispatched (inklearn/simd/clones.hpp).
namespace detail {

/// One level: bands 1 and 4 of `lo`, and (if `next` is given) the next level's lo =
/// (lofilt * lo) at every other row and column from the first (corrDn step [2 2], start [1 1]).
INKLEARN_SIMD_CLONES
void pyramid_level(const cv::Mat& lo, PyramidLevel& level, cv::Mat* next) {
  thread_local std::vector<double> pad_buffer, even_buffer, odd_buffer;
  const cv::Mat p = padded(lo, pad_buffer);
  level.band1.create(lo.size(), CV_64F);
  level.band4.create(lo.size(), CV_64F);
  const cv::Mat none;
  correlate<7, kBand1, 1>(p, none, level.band1);
  correlate<7, kBand4, 1>(p, none, level.band4);
  if (next == nullptr) return;
  const int half = (p.cols + 1) / 2;
  cv::Mat even = plane(even_buffer, p.rows, half), odd = plane(odd_buffer, p.rows, half);
  for (int r = 0; r < p.rows; ++r) {
    const double* in = p.ptr<double>(r);
    double* e = even.ptr<double>(r);
    double* o = odd.ptr<double>(r);
    for (int c = 0; c < p.cols / 2; ++c) {
      e[c] = in[2 * c];
      o[c] = in[2 * c + 1];
    }
    if (p.cols % 2 == 1) e[half - 1] = in[p.cols - 1];
  }
  next->create((lo.rows + 1) / 2, (lo.cols + 1) / 2, CV_64F);
  correlate<9, kLo, 2>(even, odd, *next);
}

/// lo0filt * image.
INKLEARN_SIMD_CLONES
void pyramid_input(const cv::Mat& image, cv::Mat& lo) {
  thread_local std::vector<double> pad_buffer;
  lo.create(image.size(), CV_64F);
  correlate<5, kLo0, 1>(padded(image, pad_buffer), cv::Mat(), lo);
}

}  // namespace detail

void steerable_pyramid_bands(const cv::Mat& image, std::vector<PyramidLevel>& levels) {
  levels.resize(kPyramidLevels);
  thread_local std::array<cv::Mat, kPyramidLevels> lo;  // one per level: reused at fixed sizes
  detail::pyramid_input(image, lo[0]);
  for (std::size_t level = 0; level < kPyramidLevels; ++level)
    detail::pyramid_level(lo[level], levels[level], level + 1 < kPyramidLevels ? &lo[level + 1] : nullptr);
}

}  // namespace inklearn::iqa
