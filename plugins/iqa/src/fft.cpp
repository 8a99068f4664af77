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

bool is_power_of_two(int n) { return n > 0 && (n & (n - 1)) == 0; }

}  // namespace

// External linkage keeps the SIMD clones dispatched (simd.hpp).
namespace detail {

/// Twiddles w^p, w^2p, w^3p of one radix-4 pass of length n (w = e^{sign 2 pi i / n}).
struct Twiddle {
  double c1, s1, c2, s2, c3, s3;
};

/// One radix-4 decimation-in-frequency Stockham pass over `n` rows at stride `s` (rows of
/// `w` contiguous values): reads x, writes y.
INKLEARN_IQA_CLONES
void radix4_pass(int n, int s, int w, const Twiddle* tw, double sign, const double* __restrict xr,
                 const double* __restrict xi, double* __restrict yr, double* __restrict yi) {
  const int n1 = n / 4;
  const std::size_t sw = static_cast<std::size_t>(s) * static_cast<std::size_t>(w);
  for (int p = 0; p < n1; ++p) {
    const Twiddle t = tw[p];
    for (int q = 0; q < s; ++q) {
      const std::size_t a = (static_cast<std::size_t>(q) + static_cast<std::size_t>(s) * p) * w;
      const std::size_t b = a + n1 * sw, c = b + n1 * sw, d = c + n1 * sw;
      const std::size_t o0 = (static_cast<std::size_t>(q) + static_cast<std::size_t>(s) * 4 * p) * w;
      const std::size_t o1 = o0 + sw, o2 = o1 + sw, o3 = o2 + sw;
#pragma GCC ivdep
      for (int x = 0; x < w; ++x) {
        const double apcr = xr[a + x] + xr[c + x], apci = xi[a + x] + xi[c + x];
        const double amcr = xr[a + x] - xr[c + x], amci = xi[a + x] - xi[c + x];
        const double bpdr = xr[b + x] + xr[d + x], bpdi = xi[b + x] + xi[d + x];
        // j (b - d) with j = sign * i.
        const double jr = -sign * (xi[b + x] - xi[d + x]), ji = sign * (xr[b + x] - xr[d + x]);
        const double t1r = amcr + jr, t1i = amci + ji;
        const double t2r = apcr - bpdr, t2i = apci - bpdi;
        const double t3r = amcr - jr, t3i = amci - ji;
        yr[o0 + x] = apcr + bpdr;
        yi[o0 + x] = apci + bpdi;
        yr[o1 + x] = t.c1 * t1r - t.s1 * t1i;
        yi[o1 + x] = t.c1 * t1i + t.s1 * t1r;
        yr[o2 + x] = t.c2 * t2r - t.s2 * t2i;
        yi[o2 + x] = t.c2 * t2i + t.s2 * t2r;
        yr[o3 + x] = t.c3 * t3r - t.s3 * t3i;
        yi[o3 + x] = t.c3 * t3i + t.s3 * t3r;
      }
    }
  }
}

/// The final radix-2 pass (n = 2) at stride s.
INKLEARN_IQA_CLONES
void radix2_pass(int s, int w, const double* __restrict xr, const double* __restrict xi, double* __restrict yr,
                 double* __restrict yi) {
  const std::size_t sw = static_cast<std::size_t>(s) * static_cast<std::size_t>(w);
#pragma GCC ivdep
  for (std::size_t k = 0; k < sw; ++k) {
    yr[k] = xr[k] + xr[k + sw];
    yi[k] = xi[k] + xi[k + sw];
    yr[k + sw] = xr[k] - xr[k + sw];
    yi[k + sw] = xi[k] - xi[k + sw];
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

/// DFT along axis 0 of the n x width planes (in_re, in_im), each value first multiplied by
/// `filter` (same layout) when given, and by `scale` at the end. Written to (out_re, out_im) as
/// n x width, or transposed (width x n) when `transpose` is set. Runs on blocks of kBlock columns
/// that stay in cache through all passes. `out` may be `in` only without `transpose`.
INKLEARN_IQA_CLONES
void transform_columns(const double* in_re, const double* in_im, const double* filter, int n, int width,
                       double sign, double scale, bool transpose, double* out_re, double* out_im) {
  Scratch& sc = scratch();
  const std::vector<detail::Twiddle>& table = twiddles(n, sign);
  const std::size_t block_size = static_cast<std::size_t>(n) * kBlock;
  for (auto* v : {&sc.ar, &sc.ai, &sc.br, &sc.bi})
    if (v->size() < block_size) v->resize(block_size);
  for (int c0 = 0; c0 < width; c0 += kBlock) {
    const int w = std::min(kBlock, width - c0);
    double *xr = sc.ar.data(), *xi = sc.ai.data(), *yr = sc.br.data(), *yi = sc.bi.data();
    for (int r = 0; r < n; ++r) {
      const std::size_t at = static_cast<std::size_t>(r) * width + c0;
      double* dr = xr + static_cast<std::size_t>(r) * w;
      double* di = xi + static_cast<std::size_t>(r) * w;
      if (filter != nullptr) {
        for (int x = 0; x < w; ++x) {
          dr[x] = in_re[at + x] * filter[at + x];
          di[x] = in_im[at + x] * filter[at + x];
        }
      } else {
        std::copy_n(in_re + at, w, dr);
        std::copy_n(in_im + at, w, di);
      }
    }
    int len = n, stride = 1;
    const Twiddle* tw = table.data();
    for (; len >= 4; len /= 4, stride *= 4) {
      detail::radix4_pass(len, stride, w, tw, sign, xr, xi, yr, yi);
      tw += len / 4;
      std::swap(xr, yr);
      std::swap(xi, yi);
    }
    if (len == 2) {
      detail::radix2_pass(stride, w, xr, xi, yr, yi);
      std::swap(xr, yr);
      std::swap(xi, yi);
    }
    if (transpose) {
      // Tiles of 8 rows keep the strided reads of the block within a few cache lines.
      for (int r0 = 0; r0 < n; r0 += 8) {
        const int r1 = std::min(r0 + 8, n);
        for (int x = 0; x < w; ++x) {
          double* dr = out_re + static_cast<std::size_t>(c0 + x) * n;
          double* di = out_im + static_cast<std::size_t>(c0 + x) * n;
          for (int r = r0; r < r1; ++r) {
            dr[r] = xr[static_cast<std::size_t>(r) * w + x] * scale;
            di[r] = xi[static_cast<std::size_t>(r) * w + x] * scale;
          }
        }
      }
    } else {
      for (int r = 0; r < n; ++r) {
        double* dr = out_re + static_cast<std::size_t>(r) * width + c0;
        double* di = out_im + static_cast<std::size_t>(r) * width + c0;
        const double* sr = xr + static_cast<std::size_t>(r) * w;
        const double* si = xi + static_cast<std::size_t>(r) * w;
        for (int x = 0; x < w; ++x) {
          dr[x] = sr[x] * scale;
          di[x] = si[x] * scale;
        }
      }
    }
  }
}

}  // namespace detail

namespace {

/// cv::dft path for sizes that are not powers of two.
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
  if (!is_power_of_two(rows) || !is_power_of_two(cols)) {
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
