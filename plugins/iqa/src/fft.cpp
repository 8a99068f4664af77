#include "fft.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <deque>
#include <utility>

#include <opencv2/core.hpp>

#include "simd.hpp"

namespace inklearn::iqa {
namespace {

constexpr double kTwoPi = 6.283185307179586476925286766559;
constexpr int kBlock = 32;  // columns transformed together: 2 x rows x 32 x 16 bytes stay in L2

/// The radix-4 path needs sides 4, 8, 16, ...
bool fft_side(int n) { return n >= 4 && (n & (n - 1)) == 0; }

}  // namespace

// External linkage keeps the SIMD clones dispatched (simd.hpp).
namespace detail {

/// Twiddles w^p, w^2p, w^3p of one radix-4 pass of length n (w = e^{sign 2 pi i / n}).
struct Twiddle {
  double c1, s1, c2, s2, c3, s3;
};

/// Rows of a block: row i of the real / imaginary parts at re + i * stride, im + i * stride
/// (a block in scratch, stride = its width, or the columns of a plane, stride = the plane's).
struct Rows {
  const double* re;
  const double* im;
  std::size_t stride;
};
struct OutRows {
  double* re;
  double* im;
  std::size_t stride;
};
/// One radix-4 decimation-in-frequency Stockham pass over `n` rows at stride `s` (rows of
/// `w` values): reads x (each value first multiplied by `filter`, laid out as x, if Filtered),
/// writes y (times `scale` if Scaled).
template <bool Filtered, bool Scaled>
[[gnu::always_inline]] inline void radix4_pass(int n, int s, int w, const Twiddle* tw, double sign, Rows x,
                                               const double* filter, OutRows y, double scale) {
  const int n1 = n / 4;
  for (int p = 0; p < n1; ++p) {
    const Twiddle t = tw[p];
    for (int q = 0; q < s; ++q) {
      const std::size_t ia = static_cast<std::size_t>(q) + static_cast<std::size_t>(s) * p;
      const std::size_t step = static_cast<std::size_t>(n1) * s;
      const std::size_t in[4] = {ia * x.stride, (ia + step) * x.stride, (ia + 2 * step) * x.stride,
                                 (ia + 3 * step) * x.stride};
      const std::size_t o0 = static_cast<std::size_t>(q) + static_cast<std::size_t>(s) * 4 * p;
      const std::size_t out[4] = {o0 * y.stride, (o0 + s) * y.stride, (o0 + 2 * s) * y.stride,
                                  (o0 + 3 * s) * y.stride};
      const double *ar = x.re + in[0], *br = x.re + in[1], *cr = x.re + in[2], *dr = x.re + in[3];
      const double *ai = x.im + in[0], *bi = x.im + in[1], *ci = x.im + in[2], *di = x.im + in[3];
      const double *fa = filter + in[0], *fb = filter + in[1], *fc = filter + in[2], *fd = filter + in[3];
      double *y0r = y.re + out[0], *y1r = y.re + out[1], *y2r = y.re + out[2], *y3r = y.re + out[3];
      double *y0i = y.im + out[0], *y1i = y.im + out[1], *y2i = y.im + out[2], *y3i = y.im + out[3];
#pragma GCC ivdep
      for (int k = 0; k < w; ++k) {
        double xar = ar[k], xai = ai[k], xbr = br[k], xbi = bi[k];
        double xcr = cr[k], xci = ci[k], xdr = dr[k], xdi = di[k];
        if constexpr (Filtered) {
          xar *= fa[k], xai *= fa[k], xbr *= fb[k], xbi *= fb[k];
          xcr *= fc[k], xci *= fc[k], xdr *= fd[k], xdi *= fd[k];
        }
        const double apcr = xar + xcr, apci = xai + xci;
        const double amcr = xar - xcr, amci = xai - xci;
        const double bpdr = xbr + xdr, bpdi = xbi + xdi;
        // j (b - d) with j = sign * i.
        const double jr = -sign * (xbi - xdi), ji = sign * (xbr - xdr);
        const double t1r = amcr + jr, t1i = amci + ji;
        const double t2r = apcr - bpdr, t2i = apci - bpdi;
        const double t3r = amcr - jr, t3i = amci - ji;
        double v[8] = {apcr + bpdr, apci + bpdi, t.c1 * t1r - t.s1 * t1i, t.c1 * t1i + t.s1 * t1r,
                       t.c2 * t2r - t.s2 * t2i, t.c2 * t2i + t.s2 * t2r, t.c3 * t3r - t.s3 * t3i, t.c3 * t3i + t.s3 * t3r};
        if constexpr (Scaled)
          for (double& e : v) e *= scale;
        y0r[k] = v[0], y0i[k] = v[1], y1r[k] = v[2], y1i[k] = v[3];
        y2r[k] = v[4], y2i[k] = v[5], y3r[k] = v[6], y3i[k] = v[7];
      }
    }
  }
}
/// The final radix-2 pass (n = 2) at stride s, times `scale` if Scaled.
template <bool Scaled>
[[gnu::always_inline]] inline void radix2_pass(int s, int w, Rows x, OutRows y, double scale) {
  for (int q = 0; q < s; ++q) {
    const double *ar = x.re + q * x.stride, *ai = x.im + q * x.stride;
    const double *br = x.re + (q + s) * x.stride, *bi = x.im + (q + s) * x.stride;
    double *y0r = y.re + q * y.stride, *y0i = y.im + q * y.stride;
    double *y1r = y.re + (q + s) * y.stride, *y1i = y.im + (q + s) * y.stride;
    const double f = Scaled ? scale : 1.0;
#pragma GCC ivdep
    for (int k = 0; k < w; ++k) {
      const double v0r = ar[k] + br[k], v0i = ai[k] + bi[k], v1r = ar[k] - br[k], v1i = ai[k] - bi[k];
      y0r[k] = Scaled ? v0r * f : v0r;
      y0i[k] = Scaled ? v0i * f : v0i;
      y1r[k] = Scaled ? v1r * f : v1r;
      y1i[k] = Scaled ? v1i * f : v1i;
    }
  }
}
}  // namespace detail

namespace {

/// Twiddle tables of every radix-4 pass of one length and direction.
struct TwiddleTable {
  int n = 0;
  double sign = 0.0;
  std::vector<detail::Twiddle> twiddles;
};

const std::vector<detail::Twiddle>& twiddles(int n, double sign) {
  thread_local std::deque<TwiddleTable> tables;  // the lengths and directions in use; stable references
  for (const TwiddleTable& t : tables)
    if (t.n == n && t.sign == sign) return t.twiddles;
  TwiddleTable t;
  t.n = n;
  t.sign = sign;
  for (int len = n; len >= 4; len /= 4)
    for (int p = 0; p < len / 4; ++p) {
      const double angle = sign * kTwoPi * p / len;
      t.twiddles.push_back({std::cos(angle), std::sin(angle), std::cos(2 * angle), std::sin(2 * angle),
                            std::cos(3 * angle), std::sin(3 * angle)});
    }
  tables.push_back(std::move(t));
  return tables.back().twiddles;
}

/// Work buffers of the calling thread (reused across calls: no allocation in steady state).
struct Scratch {
  std::vector<double> ar, ai, br, bi, tr, ti;
};
Scratch& scratch() {
  thread_local Scratch s;
  return s;
}

}  // namespace

namespace detail {

/// DFT along axis 0 of the n x width planes (in_re, in_im), n >= 4, each value first multiplied
/// by `filter` (same layout) when given, and by `scale` at the end. Written to (out_re, out_im)
/// as n x width, or transposed (width x n) when `transpose` is set. Runs on blocks of kBlock
/// columns that stay in cache through the inner passes; the first pass reads the planes (and the
/// filter) directly and, without `transpose`, the last one writes them, so `out` must not be `in`.
INKLEARN_IQA_CLONES
void transform_columns(const double* in_re, const double* in_im, const double* filter, int n, int width,
                       double sign, double scale, bool transpose, double* out_re, double* out_im) {
  Scratch& sc = scratch();
  const std::vector<Twiddle>& table = twiddles(n, sign);
  const std::size_t block_size = static_cast<std::size_t>(n) * kBlock;
  for (auto* v : {&sc.ar, &sc.ai, &sc.br, &sc.bi})
    if (v->size() < block_size) v->resize(block_size);
  const std::size_t plane_stride = static_cast<std::size_t>(width);
  for (int c0 = 0; c0 < width; c0 += kBlock) {
    const int w = std::min(kBlock, width - c0);
    const OutRows buffers[2] = {{sc.ar.data(), sc.ai.data(), static_cast<std::size_t>(w)},
                                {sc.br.data(), sc.bi.data(), static_cast<std::size_t>(w)}};
    const OutRows direct = {out_re + c0, out_im + c0, plane_stride};
    Rows x = {in_re + c0, in_im + c0, plane_stride};
    int next = 0, len = n, stride = 1;
    const Twiddle* tw = table.data();
    for (; len >= 4; len /= 4, stride *= 4) {
      const bool first = len == n, last = len == 4 && !transpose;
      const OutRows y = last ? direct : buffers[next];
      if (first && filter != nullptr) {
        if (last) radix4_pass<true, true>(len, stride, w, tw, sign, x, filter + c0, y, scale);
        else radix4_pass<true, false>(len, stride, w, tw, sign, x, filter + c0, y, scale);
      } else {
        if (last) radix4_pass<false, true>(len, stride, w, tw, sign, x, nullptr, y, scale);
        else radix4_pass<false, false>(len, stride, w, tw, sign, x, nullptr, y, scale);
      }
      tw += len / 4;
      x = {y.re, y.im, y.stride};
      next ^= 1;
    }
    if (len == 2) {
      const OutRows y = transpose ? buffers[next] : direct;
      if (transpose) radix2_pass<false>(stride, w, x, y, scale);
      else radix2_pass<true>(stride, w, x, y, scale);
      x = {y.re, y.im, y.stride};
    }
    if (transpose) {
      // Tiles of 8 rows keep the strided reads of the block within a few cache lines.
      for (int r0 = 0; r0 < n; r0 += 8) {
        const int r1 = std::min(r0 + 8, n);
        for (int k = 0; k < w; ++k) {
          double* dr = out_re + static_cast<std::size_t>(c0 + k) * n;
          double* di = out_im + static_cast<std::size_t>(c0 + k) * n;
          for (int r = r0; r < r1; ++r) {
            dr[r] = x.re[static_cast<std::size_t>(r) * x.stride + k] * scale;
            di[r] = x.im[static_cast<std::size_t>(r) * x.stride + k] * scale;
          }
        }
      }
    }
  }
}
}  // namespace detail

namespace {

/// cv::dft path for sides that are not powers of two from 4 up.
void dft2_opencv(const double* re, const double* im, const double* filter, int rows, int cols, bool inverse,
                 double* out_re, double* out_im) {
  cv::Mat planes[] = {cv::Mat(rows, cols, CV_64F, const_cast<double*>(re)).clone(),
                      cv::Mat(rows, cols, CV_64F, const_cast<double*>(im)).clone()};
  if (filter != nullptr) {
    const cv::Mat f(rows, cols, CV_64F, const_cast<double*>(filter));
    planes[0] = planes[0].mul(f);
    planes[1] = planes[1].mul(f);
  }
  cv::Mat complex, result;
  cv::merge(planes, 2, complex);
  cv::dft(complex, result, inverse ? cv::DFT_INVERSE | cv::DFT_SCALE : 0);
  cv::Mat transposed;
  cv::transpose(result, transposed);
  cv::Mat out[2] = {cv::Mat(cols, rows, CV_64F, out_re), cv::Mat(cols, rows, CV_64F, out_im)};
  cv::split(transposed, out);
}

}  // namespace

void dft2_transposed(const double* re, const double* im, const double* filter, int rows, int cols, bool inverse,
                     double* out_re, double* out_im) {
  if (!fft_side(rows) || !fft_side(cols)) {
    dft2_opencv(re, im, filter, rows, cols, inverse, out_re, out_im);
    return;
  }
  const double sign = inverse ? 1.0 : -1.0;
  Scratch& sc = scratch();
  const std::size_t n = static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols);
  if (sc.tr.size() < n) sc.tr.resize(n);
  if (sc.ti.size() < n) sc.ti.resize(n);
  // Along axis 0, written transposed (cols x rows); then along its axis 0, the original axis 1.
  detail::transform_columns(re, im, filter, rows, cols, sign, 1.0, true, sc.tr.data(), sc.ti.data());
  const double scale = inverse ? 1.0 / static_cast<double>(n) : 1.0;
  detail::transform_columns(sc.tr.data(), sc.ti.data(), nullptr, cols, rows, sign, scale, false, out_re, out_im);
}

void dft2_transposed(std::vector<double>& re, std::vector<double>& im, int rows, int cols, bool inverse) {
  dft2_transposed(re.data(), im.data(), nullptr, rows, cols, inverse, re.data(), im.data());
}

}  // namespace inklearn::iqa
