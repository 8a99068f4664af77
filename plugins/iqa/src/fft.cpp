#include "fft.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <deque>
#include <utility>

#include <opencv2/core.hpp>
#if defined(__SSE2__)
#include <xmmintrin.h>
#endif

#include "inklearn/simd/clones.hpp"

namespace inklearn::iqa {
namespace {

constexpr double kTwoPi = 6.283185307179586476925286766559;

/// The radix-4 path needs sides 4, 8, 16, ...
bool fft_side(int n) { return n >= 4 && (n & (n - 1)) == 0; }

}  // namespace

// External linkage keeps the SIMD clones dispatched (inklearn/simd/clones.hpp).
namespace detail {

/// Twiddles w^p, w^2p, w^3p of one radix-4 pass of length n (w = e^{sign 2 pi i / n}).
template <class T>
struct Twiddle {
  T c1, s1, c2, s2, c3, s3;
};

/// Rows of a block: row i of the real / imaginary parts at re + i * stride, im + i * stride
/// (a block in scratch, stride = its width, or the columns of a plane, stride = the plane's).
template <class T>
struct Rows {
  const T* re;
  const T* im;
  std::size_t stride;
};
template <class T>
struct OutRows {
  T* re;
  T* im;
  std::size_t stride;
};
/// One radix-4 decimation-in-frequency Stockham pass over `n` rows at stride `s` (rows of
/// `w` values): reads x (each value first multiplied by `filter`, laid out as x, if Filtered),
/// writes y (times `scale` if Scaled).
template <bool Filtered, bool Scaled, class T>
[[gnu::always_inline]] inline void radix4_pass(int n, int s, int w, const Twiddle<T>* tw, T sign, Rows<T> x,
                                               const T* filter, OutRows<T> y, T scale) {
  const int n1 = n / 4;
  for (int p = 0; p < n1; ++p) {
    const Twiddle<T> t = tw[p];
    for (int q = 0; q < s; ++q) {
      const std::size_t ia = static_cast<std::size_t>(q) + static_cast<std::size_t>(s) * p;
      const std::size_t step = static_cast<std::size_t>(n1) * s;
      const std::size_t in[4] = {ia * x.stride, (ia + step) * x.stride, (ia + 2 * step) * x.stride,
                                 (ia + 3 * step) * x.stride};
      const std::size_t o0 = static_cast<std::size_t>(q) + static_cast<std::size_t>(s) * 4 * p;
      const std::size_t out[4] = {o0 * y.stride, (o0 + s) * y.stride, (o0 + 2 * s) * y.stride, (o0 + 3 * s) * y.stride};
      const T *ar = x.re + in[0], *br = x.re + in[1], *cr = x.re + in[2], *dr = x.re + in[3];
      const T *ai = x.im + in[0], *bi = x.im + in[1], *ci = x.im + in[2], *di = x.im + in[3];
      const T *fa = filter + in[0], *fb = filter + in[1], *fc = filter + in[2], *fd = filter + in[3];
      T *y0r = y.re + out[0], *y1r = y.re + out[1], *y2r = y.re + out[2], *y3r = y.re + out[3];
      T *y0i = y.im + out[0], *y1i = y.im + out[1], *y2i = y.im + out[2], *y3i = y.im + out[3];
#pragma GCC ivdep
      for (int k = 0; k < w; ++k) {
        T xar = ar[k], xai = ai[k], xbr = br[k], xbi = bi[k];
        T xcr = cr[k], xci = ci[k], xdr = dr[k], xdi = di[k];
        if constexpr (Filtered) {
          xar *= fa[k], xai *= fa[k], xbr *= fb[k], xbi *= fb[k];
          xcr *= fc[k], xci *= fc[k], xdr *= fd[k], xdi *= fd[k];
        }
        const T apcr = xar + xcr, apci = xai + xci;
        const T amcr = xar - xcr, amci = xai - xci;
        const T bpdr = xbr + xdr, bpdi = xbi + xdi;
        // j (b - d) with j = sign * i.
        const T jr = -sign * (xbi - xdi), ji = sign * (xbr - xdr);
        const T t1r = amcr + jr, t1i = amci + ji;
        const T t2r = apcr - bpdr, t2i = apci - bpdi;
        const T t3r = amcr - jr, t3i = amci - ji;
        T v[8] = {apcr + bpdr,
                  apci + bpdi,
                  t.c1 * t1r - t.s1 * t1i,
                  t.c1 * t1i + t.s1 * t1r,
                  t.c2 * t2r - t.s2 * t2i,
                  t.c2 * t2i + t.s2 * t2r,
                  t.c3 * t3r - t.s3 * t3i,
                  t.c3 * t3i + t.s3 * t3r};
        if constexpr (Scaled)
          for (T& e : v) e *= scale;
        y0r[k] = v[0], y0i[k] = v[1], y1r[k] = v[2], y1i[k] = v[3];
        y2r[k] = v[4], y2i[k] = v[5], y3r[k] = v[6], y3i[k] = v[7];
      }
    }
  }
}
/// The final radix-2 pass (n = 2) at stride s, times `scale` if Scaled.
template <bool Scaled, class T>
[[gnu::always_inline]] inline void radix2_pass(int s, int w, Rows<T> x, OutRows<T> y, T scale) {
  for (int q = 0; q < s; ++q) {
    const T *ar = x.re + q * x.stride, *ai = x.im + q * x.stride;
    const T *br = x.re + (q + s) * x.stride, *bi = x.im + (q + s) * x.stride;
    T *y0r = y.re + q * y.stride, *y0i = y.im + q * y.stride;
    T *y1r = y.re + (q + s) * y.stride, *y1i = y.im + (q + s) * y.stride;
    const T f = Scaled ? scale : T(1);
#pragma GCC ivdep
    for (int k = 0; k < w; ++k) {
      const T v0r = ar[k] + br[k], v0i = ai[k] + bi[k], v1r = ar[k] - br[k], v1i = ai[k] - bi[k];
      y0r[k] = Scaled ? v0r * f : v0r;
      y0i[k] = Scaled ? v0i * f : v0i;
      y1r[k] = Scaled ? v1r * f : v1r;
      y1i[k] = Scaled ? v1i * f : v1i;
    }
  }
}

#if defined(__GNUC__) && !defined(__clang__)
/// kTile x kTile values of a block, in 32-byte GCC vectors (AVX registers; SSE pairs in the
/// generic clone): a tile is transposed by shuffles in registers instead of one strided read per
/// value.
template <class T>
struct Tile;
template <>
struct Tile<float> {
  static constexpr int kTile = 8;
  using V = float __attribute__((vector_size(32)));
  using I = int __attribute__((vector_size(32)));
  /// v[i] = row i in, column i out (the 8 x 8 unpack / shuffle / lane-swap network).
  [[gnu::always_inline]] static void transpose(V (&v)[kTile]) {
    V t[kTile], u[kTile];
    for (int i = 0; i < kTile; i += 2) {
      t[i] = __builtin_shuffle(v[i], v[i + 1], I{0, 8, 1, 9, 4, 12, 5, 13});
      t[i + 1] = __builtin_shuffle(v[i], v[i + 1], I{2, 10, 3, 11, 6, 14, 7, 15});
    }
    for (int i = 0; i < kTile; i += 4) {
      u[i] = __builtin_shuffle(t[i], t[i + 2], I{0, 1, 8, 9, 4, 5, 12, 13});
      u[i + 1] = __builtin_shuffle(t[i], t[i + 2], I{2, 3, 10, 11, 6, 7, 14, 15});
      u[i + 2] = __builtin_shuffle(t[i + 1], t[i + 3], I{0, 1, 8, 9, 4, 5, 12, 13});
      u[i + 3] = __builtin_shuffle(t[i + 1], t[i + 3], I{2, 3, 10, 11, 6, 7, 14, 15});
    }
    for (int i = 0; i < 4; ++i) {
      v[i] = __builtin_shuffle(u[i], u[i + 4], I{0, 1, 2, 3, 8, 9, 10, 11});
      v[i + 4] = __builtin_shuffle(u[i], u[i + 4], I{4, 5, 6, 7, 12, 13, 14, 15});
    }
  }
};
template <>
struct Tile<double> {
  static constexpr int kTile = 4;
  using V = double __attribute__((vector_size(32)));
  using I = long long __attribute__((vector_size(32)));
  [[gnu::always_inline]] static void transpose(V (&v)[kTile]) {
    const V t0 = __builtin_shuffle(v[0], v[1], I{0, 4, 2, 6}), t1 = __builtin_shuffle(v[0], v[1], I{1, 5, 3, 7});
    const V t2 = __builtin_shuffle(v[2], v[3], I{0, 4, 2, 6}), t3 = __builtin_shuffle(v[2], v[3], I{1, 5, 3, 7});
    v[0] = __builtin_shuffle(t0, t2, I{0, 1, 4, 5});
    v[1] = __builtin_shuffle(t1, t3, I{0, 1, 4, 5});
    v[2] = __builtin_shuffle(t0, t2, I{2, 3, 6, 7});
    v[3] = __builtin_shuffle(t1, t3, I{2, 3, 6, 7});
  }
};
#endif

/// dst[k * dst_stride + r] = src[r * src_stride + k] * scale for r < rows, k < cols: whole tiles
/// through registers (the same products, only moved differently), the edges value by value.
template <class T>
[[gnu::always_inline]] inline void transpose_block(const T* src, std::size_t src_stride, int rows, int cols, T scale,
                                                   T* dst, std::size_t dst_stride) {
  int tiled_rows = 0, tiled_cols = 0;
#if defined(__GNUC__) && !defined(__clang__)
  using Kernel = Tile<T>;
  constexpr int kTile = Kernel::kTile;
  using V = typename Kernel::V;
  tiled_rows = rows - rows % kTile;
  tiled_cols = cols - cols % kTile;
  for (int r0 = 0; r0 < tiled_rows; r0 += kTile)
    for (int k0 = 0; k0 < tiled_cols; k0 += kTile) {
      V v[kTile];
      for (int i = 0; i < kTile; ++i)
        std::memcpy(&v[i], src + static_cast<std::size_t>(r0 + i) * src_stride + k0, sizeof(V));
      Kernel::transpose(v);
      for (int i = 0; i < kTile; ++i) {
        const V scaled = v[i] * scale;
        std::memcpy(dst + static_cast<std::size_t>(k0 + i) * dst_stride + r0, &scaled, sizeof(V));
      }
    }
#endif
  // The edges: columns right of the tiles (all rows), then rows below them (tiled columns).
  for (int k = tiled_cols; k < cols; ++k)
    for (int r = 0; r < rows; ++r)
      dst[static_cast<std::size_t>(k) * dst_stride + r] = src[static_cast<std::size_t>(r) * src_stride + k] * scale;
  for (int k = 0; k < tiled_cols; ++k)
    for (int r = tiled_rows; r < rows; ++r)
      dst[static_cast<std::size_t>(k) * dst_stride + r] = src[static_cast<std::size_t>(r) * src_stride + k] * scale;
}
}  // namespace detail

namespace {

/// Twiddle tables of every radix-4 pass of one length and direction, computed in double.
template <class T>
struct TwiddleTable {
  int n = 0;
  bool inverse = false;
  std::vector<detail::Twiddle<T>> twiddles;
};

template <class T>
const std::vector<detail::Twiddle<T>>& twiddles(int n, bool inverse) {
  thread_local std::deque<TwiddleTable<T>> tables;  // the lengths and directions in use; stable references
  for (const TwiddleTable<T>& t : tables)
    if (t.n == n && t.inverse == inverse) return t.twiddles;
  TwiddleTable<T> t;
  t.n = n;
  t.inverse = inverse;
  const double sign = inverse ? 1.0 : -1.0;
  for (int len = n; len >= 4; len /= 4)
    for (int p = 0; p < len / 4; ++p) {
      const double angle = sign * kTwoPi * p / len;
      t.twiddles.push_back({static_cast<T>(std::cos(angle)), static_cast<T>(std::sin(angle)),
                            static_cast<T>(std::cos(2 * angle)), static_cast<T>(std::sin(2 * angle)),
                            static_cast<T>(std::cos(3 * angle)), static_cast<T>(std::sin(3 * angle))});
    }
  tables.push_back(std::move(t));
  return tables.back().twiddles;
}

/// Work buffers of the calling thread (reused across calls: no allocation in steady state).
template <class T>
struct Scratch {
  std::vector<T> ar, ai, br, bi, tr, ti;
};
template <class T>
Scratch<T>& scratch() {
  thread_local Scratch<T> s;
  return s;
}

/// DFT along axis 0 of the n x width planes (in_re, in_im), n >= 4, each value first multiplied
/// by `filter` (same layout) when given, and by `scale` at the end. Written to (out_re, out_im)
/// as n x width, or transposed (width x n) when `transpose` is set. Runs on blocks of columns
/// (256 bytes of each row: 32 doubles or 64 floats) that stay in cache through the inner passes;
/// the first pass reads the planes (and the filter) directly and, without `transpose`, the last
/// one writes them, so `out` must not be `in`.
template <class T>
[[gnu::always_inline]] inline void transform_columns_impl(const T* in_re, const T* in_im, const T* filter, int n,
                                                          int width, bool inverse, T scale, bool transpose, T* out_re,
                                                          T* out_im) {
  using detail::OutRows;
  using detail::Rows;
  using detail::Twiddle;
  constexpr int kBlock = static_cast<int>(256 / sizeof(T));
  const T sign = inverse ? T(1) : T(-1);
  Scratch<T>& sc = scratch<T>();
  const std::vector<Twiddle<T>>& table = twiddles<T>(n, inverse);
  const std::size_t block_size = static_cast<std::size_t>(n) * kBlock;
  for (auto* v : {&sc.ar, &sc.ai, &sc.br, &sc.bi})
    if (v->size() < block_size) v->resize(block_size);
  const std::size_t plane_stride = static_cast<std::size_t>(width);
  for (int c0 = 0; c0 < width; c0 += kBlock) {
    const int w = std::min(kBlock, width - c0);
    const OutRows<T> buffers[2] = {{sc.ar.data(), sc.ai.data(), static_cast<std::size_t>(w)},
                                   {sc.br.data(), sc.bi.data(), static_cast<std::size_t>(w)}};
    const OutRows<T> direct = {out_re + c0, out_im + c0, plane_stride};
    Rows<T> x = {in_re + c0, in_im + c0, plane_stride};
    int next = 0, len = n, stride = 1;
    const Twiddle<T>* tw = table.data();
    for (; len >= 4; len /= 4, stride *= 4) {
      const bool first = len == n, last = len == 4 && !transpose;
      const OutRows<T> y = last ? direct : buffers[next];
      // Rows of exactly w values in and out (the scratch blocks, or a plane one block wide): the
      // `stride` rows of w values a butterfly's q runs over are contiguous, so they are one row of
      // stride * w values (the same operations on every value, in longer vector loops).
      const bool rows_of_w = x.stride == static_cast<std::size_t>(w) && y.stride == static_cast<std::size_t>(w);
      const int s = rows_of_w ? 1 : stride, sw = rows_of_w ? stride * w : w;
      const std::size_t row = static_cast<std::size_t>(rows_of_w ? sw : 0);
      const Rows<T> xs = rows_of_w ? Rows<T>{x.re, x.im, row} : x;
      const OutRows<T> ys = rows_of_w ? OutRows<T>{y.re, y.im, row} : y;
      if (first && filter != nullptr) {
        if (last)
          detail::radix4_pass<true, true>(len, s, sw, tw, sign, xs, filter + c0, ys, scale);
        else
          detail::radix4_pass<true, false>(len, s, sw, tw, sign, xs, filter + c0, ys, scale);
      } else {
        if (last)
          detail::radix4_pass<false, true>(len, s, sw, tw, sign, xs, static_cast<const T*>(nullptr), ys, scale);
        else
          detail::radix4_pass<false, false>(len, s, sw, tw, sign, xs, static_cast<const T*>(nullptr), ys, scale);
      }
      tw += len / 4;
      x = {y.re, y.im, y.stride};
      next ^= 1;
    }
    if (len == 2) {
      const OutRows<T> y = transpose ? buffers[next] : direct;
      const bool rows_of_w = x.stride == static_cast<std::size_t>(w) && y.stride == static_cast<std::size_t>(w);
      const std::size_t row = static_cast<std::size_t>(stride) * static_cast<std::size_t>(w);
      const Rows<T> xs = rows_of_w ? Rows<T>{x.re, x.im, row} : x;
      const OutRows<T> ys = rows_of_w ? OutRows<T>{y.re, y.im, row} : y;
      const int s = rows_of_w ? 1 : stride, sw = rows_of_w ? stride * w : w;
      if (transpose)
        detail::radix2_pass<false>(s, sw, xs, ys, scale);
      else
        detail::radix2_pass<true>(s, sw, xs, ys, scale);
      x = {y.re, y.im, y.stride};
    }
    if (transpose) {
      const std::size_t out_at = static_cast<std::size_t>(c0) * static_cast<std::size_t>(n);
      detail::transpose_block(x.re, x.stride, n, w, scale, out_re + out_at, static_cast<std::size_t>(n));
      detail::transpose_block(x.im, x.stride, n, w, scale, out_im + out_at, static_cast<std::size_t>(n));
    }
  }
}

}  // namespace

// One SIMD-cloned entry per precision (inklearn/simd/clones.hpp: clones need external linkage,
// and GCC clones plain functions, not templates); the template above is inlined into each clone.
namespace detail {
INKLEARN_SIMD_CLONES
void transform_columns(const double* in_re, const double* in_im, const double* filter, int n, int width, bool inverse,
                       double scale, bool transpose, double* out_re, double* out_im) {
  transform_columns_impl(in_re, in_im, filter, n, width, inverse, scale, transpose, out_re, out_im);
}
INKLEARN_SIMD_CLONES
void transform_columns(const float* in_re, const float* in_im, const float* filter, int n, int width, bool inverse,
                       float scale, bool transpose, float* out_re, float* out_im) {
  transform_columns_impl(in_re, in_im, filter, n, width, inverse, scale, transpose, out_re, out_im);
}
}  // namespace detail

namespace {

/// cv::dft path for sides that are not powers of two from 4 up.
template <class T>
void dft2_opencv(const T* re, const T* im, const T* filter, int rows, int cols, bool inverse, T* out_re, T* out_im) {
  constexpr int kType = cv::traits::Type<T>::value;
  cv::Mat planes[] = {cv::Mat(rows, cols, kType, const_cast<T*>(re)).clone(),
                      cv::Mat(rows, cols, kType, const_cast<T*>(im)).clone()};
  if (filter != nullptr) {
    const cv::Mat f(rows, cols, kType, const_cast<T*>(filter));
    planes[0] = planes[0].mul(f);
    planes[1] = planes[1].mul(f);
  }
  cv::Mat complex, result;
  cv::merge(planes, 2, complex);
  cv::dft(complex, result, inverse ? cv::DFT_INVERSE | cv::DFT_SCALE : 0);
  cv::Mat transposed;
  cv::transpose(result, transposed);
  cv::Mat out[2] = {cv::Mat(cols, rows, kType, out_re), cv::Mat(cols, rows, kType, out_im)};
  cv::split(transposed, out);
}

/// Sets the SSE/AVX flush-to-zero and denormals-are-zero modes of the calling thread for its
/// lifetime (x86-64): a float transform of values spanning many decades (filter tails times
/// twiddle residues) could otherwise meet subnormal operands, which are slow; they are below
/// 1e-38, far under the float rounding of any value that matters.
class FlushDenormals {
 public:
#if defined(__SSE2__)
  FlushDenormals() : saved_(_mm_getcsr()) { _mm_setcsr(saved_ | 0x8040u); }
  ~FlushDenormals() { _mm_setcsr(saved_); }

 private:
  unsigned saved_;
#else
  FlushDenormals() {}
#endif
};

}  // namespace

template <class T>
void dft2_transposed(const T* re, const T* im, const T* filter, int rows, int cols, bool inverse, T* out_re,
                     T* out_im) {
  if (!fft_side(rows) || !fft_side(cols)) {
    dft2_opencv(re, im, filter, rows, cols, inverse, out_re, out_im);
    return;
  }
  const FlushDenormals flush;
  Scratch<T>& sc = scratch<T>();
  const std::size_t n = static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols);
  if (sc.tr.size() < n) sc.tr.resize(n);
  if (sc.ti.size() < n) sc.ti.resize(n);
  // Along axis 0, written transposed (cols x rows); then along its axis 0, the original axis 1.
  detail::transform_columns(re, im, filter, rows, cols, inverse, T(1), true, sc.tr.data(), sc.ti.data());
  const T scale = inverse ? static_cast<T>(1.0 / static_cast<double>(n)) : T(1);
  detail::transform_columns(sc.tr.data(), sc.ti.data(), static_cast<const T*>(nullptr), cols, rows, inverse, scale,
                            false, out_re, out_im);
}

template <class T>
void dft2_transposed(std::vector<T>& re, std::vector<T>& im, int rows, int cols, bool inverse) {
  dft2_transposed(re.data(), im.data(), static_cast<const T*>(nullptr), rows, cols, inverse, re.data(), im.data());
}

template void dft2_transposed(const double*, const double*, const double*, int, int, bool, double*, double*);
template void dft2_transposed(const float*, const float*, const float*, int, int, bool, float*, float*);
template void dft2_transposed(std::vector<double>&, std::vector<double>&, int, int, bool);
template void dft2_transposed(std::vector<float>&, std::vector<float>&, int, int, bool);

}  // namespace inklearn::iqa
