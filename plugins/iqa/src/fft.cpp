#include "fft.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include <opencv2/core.hpp>

#include "simd.hpp"

namespace inklearn::iqa {
namespace {

constexpr double kTwoPi = 6.283185307179586476925286766559;
constexpr int kBlock = 32;  // columns transformed together: 2 x rows x 32 x 16 bytes stay in L2

bool is_power_of_two(int n) { return n > 0 && (n & (n - 1)) == 0; }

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

/// Work buffers of the calling thread (reused across calls: no allocation in steady state).
struct Scratch {
  std::vector<double> ar, ai, br, bi, tr, ti;
  std::vector<Twiddle> twiddles;
};
Scratch& scratch() {
  thread_local Scratch s;
  return s;
}

/// DFT along axis 0 of an n x width plane pair (n a power of two), in place, times `scale`.
void transform_columns(double* re, double* im, int n, int width, double sign, double scale) {
  Scratch& sc = scratch();
  // Twiddle tables of every radix-4 pass, computed once per call.
  sc.twiddles.clear();
  for (int len = n; len >= 4; len /= 4)
    for (int p = 0; p < len / 4; ++p) {
      const double angle = sign * kTwoPi * p / len;
      const double c1 = std::cos(angle), s1 = std::sin(angle);
      const double c2 = std::cos(2 * angle), s2 = std::sin(2 * angle);
      const double c3 = std::cos(3 * angle), s3 = std::sin(3 * angle);
      sc.twiddles.push_back({c1, s1, c2, s2, c3, s3});
    }
  const std::size_t block_size = static_cast<std::size_t>(n) * kBlock;
  for (auto* v : {&sc.ar, &sc.ai, &sc.br, &sc.bi})
    if (v->size() < block_size) v->resize(block_size);
  for (int c0 = 0; c0 < width; c0 += kBlock) {
    const int w = std::min(kBlock, width - c0);
    double *xr = sc.ar.data(), *xi = sc.ai.data(), *yr = sc.br.data(), *yi = sc.bi.data();
    for (int r = 0; r < n; ++r) {
      std::copy_n(re + static_cast<std::size_t>(r) * width + c0, w, xr + static_cast<std::size_t>(r) * w);
      std::copy_n(im + static_cast<std::size_t>(r) * width + c0, w, xi + static_cast<std::size_t>(r) * w);
    }
    int len = n, stride = 1;
    const Twiddle* tw = sc.twiddles.data();
    for (; len >= 4; len /= 4, stride *= 4) {
      radix4_pass(len, stride, w, tw, sign, xr, xi, yr, yi);
      tw += len / 4;
      std::swap(xr, yr);
      std::swap(xi, yi);
    }
    if (len == 2) {
      radix2_pass(stride, w, xr, xi, yr, yi);
      std::swap(xr, yr);
      std::swap(xi, yi);
    }
    for (int r = 0; r < n; ++r) {
      double* dr = re + static_cast<std::size_t>(r) * width + c0;
      double* di = im + static_cast<std::size_t>(r) * width + c0;
      const double* sr = xr + static_cast<std::size_t>(r) * w;
      const double* si = xi + static_cast<std::size_t>(r) * w;
      for (int x = 0; x < w; ++x) {
        dr[x] = sr[x] * scale;
        di[x] = si[x] * scale;
      }
    }
  }
}

/// cv::dft path for sizes that are not powers of two.
void dft2_opencv(std::vector<double>& re, std::vector<double>& im, int rows, int cols, bool inverse) {
  cv::Mat planes[] = {cv::Mat(rows, cols, CV_64F, re.data()), cv::Mat(rows, cols, CV_64F, im.data())};
  cv::Mat complex, result;
  cv::merge(planes, 2, complex);
  cv::dft(complex, result, inverse ? cv::DFT_INVERSE | cv::DFT_SCALE : 0);
  cv::Mat transposed;
  cv::transpose(result, transposed);
  cv::Mat out[2] = {cv::Mat(cols, rows, CV_64F, re.data()), cv::Mat(cols, rows, CV_64F, im.data())};
  cv::split(transposed, out);
}

}  // namespace

void transpose_plane(const std::vector<double>& in, int rows, int cols, std::vector<double>& out) {
  out.resize(in.size());
  constexpr int kTile = 16;
  for (int i0 = 0; i0 < rows; i0 += kTile)
    for (int j0 = 0; j0 < cols; j0 += kTile) {
      const int i1 = std::min(i0 + kTile, rows), j1 = std::min(j0 + kTile, cols);
      for (int i = i0; i < i1; ++i)
        for (int j = j0; j < j1; ++j)
          out[static_cast<std::size_t>(j) * rows + i] = in[static_cast<std::size_t>(i) * cols + j];
    }
}

void dft2_transposed(std::vector<double>& re, std::vector<double>& im, int rows, int cols, bool inverse) {
  if (!is_power_of_two(rows) || !is_power_of_two(cols)) {
    dft2_opencv(re, im, rows, cols, inverse);
    return;
  }
  const double sign = inverse ? 1.0 : -1.0;
  transform_columns(re.data(), im.data(), rows, cols, sign, 1.0);
  Scratch& sc = scratch();
  transpose_plane(re, rows, cols, sc.tr);
  transpose_plane(im, rows, cols, sc.ti);
  std::swap(re, sc.tr);
  std::swap(im, sc.ti);
  const double scale = inverse ? 1.0 / (static_cast<double>(rows) * cols) : 1.0;
  transform_columns(re.data(), im.data(), cols, rows, sign, scale);
}

}  // namespace inklearn::iqa
