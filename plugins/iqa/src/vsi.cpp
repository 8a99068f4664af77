#include "vsi.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>
#include <vector>

#include "fft.hpp"
#include "image_ops.hpp"

namespace inklearn::iqa {
namespace {

constexpr int kSdspSide = 256;  // SDSP works at 256x256 whatever the input size
constexpr double kOmega0 = 0.021, kSigmaF = 1.34, kSigmaD = 145.0, kSigmaC = 0.001;
constexpr double kC1 = 1.27, kC2 = 386.0, kC3 = 130.0, kAlpha = 0.4, kBeta = 0.02;

/// torch.nn.functional.interpolate(mode='bilinear') of a single-channel image.
cv::Mat resize_bilinear(const cv::Mat& src, int rows, int cols, bool align_corners) {
  if (src.rows == rows && src.cols == cols) return src;
  auto source_index = [align_corners](int dst, int in, int out) {
    if (align_corners) return out > 1 ? dst * (in - 1) / static_cast<double>(out - 1) : 0.0;
    return std::max((dst + 0.5) * in / static_cast<double>(out) - 0.5, 0.0);
  };
  cv::Mat out(rows, cols, CV_64F);
  for (int y = 0; y < rows; ++y) {
    const double sy = source_index(y, src.rows, rows);
    const int y0 = static_cast<int>(sy), y1 = y0 + (y0 < src.rows - 1 ? 1 : 0);
    const double ly = sy - y0;
    for (int x = 0; x < cols; ++x) {
      const double sx = source_index(x, src.cols, cols);
      const int x0 = static_cast<int>(sx), x1 = x0 + (x0 < src.cols - 1 ? 1 : 0);
      const double lx = sx - x0;
      out.at<double>(y, x) = (1.0 - ly) * ((1.0 - lx) * src.at<double>(y0, x0) + lx * src.at<double>(y0, x1)) +
                             ly * ((1.0 - lx) * src.at<double>(y1, x0) + lx * src.at<double>(y1, x1));
    }
  }
  return out;
}

/// CIELAB (D50 white, as piq's rgb2lab) of the RGB colour (v, v, v), v in 0..255.
std::array<double, 3> lab_of_gray(double v) {
  const double c = v / 255.0;
  const double lin = c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
  const double xyz[3] = {0.4124564 * lin + 0.3575761 * lin + 0.1804375 * lin,
                         0.2126729 * lin + 0.7151522 * lin + 0.0721750 * lin,
                         0.0193339 * lin + 0.1191920 * lin + 0.9503041 * lin};
  const double white[3] = {0.9642119944211994, 1.0, 0.8251882845188288};
  double f[3];
  for (int k = 0; k < 3; ++k) {
    const double t = xyz[k] / white[k];
    f[k] = t > 0.008856 ? std::pow(t, 1.0 / 3.0) : (903.3 * t + 16.0) / 116.0;
  }
  return {116.0 * f[1] - 16.0, 500.0 * f[0] - 500.0 * f[1], 200.0 * f[1] - 200.0 * f[2]};
}

/// The three CIELAB planes of a gray image, written to `lab` (a lookup table serves the 256
/// integral levels).
void lab_planes(const cv::Mat& gray, std::array<cv::Mat, 3>& lab) {
  static const auto lut = [] {
    std::array<std::array<double, 3>, 256> t{};
    for (int v = 0; v < 256; ++v) t[static_cast<std::size_t>(v)] = lab_of_gray(v);
    return t;
  }();
  for (auto& m : lab) m.create(gray.size(), CV_64F);
  const double* in = gray.ptr<double>();
  double *l = lab[0].ptr<double>(), *a = lab[1].ptr<double>(), *b = lab[2].ptr<double>();
  const std::size_t total = gray.total();  // hoisted: cv::Mat::total is not inlined
  for (std::size_t k = 0; k < total; ++k) {
    const double v = in[k];
    const bool integral = v >= 0.0 && v <= 255.0 && static_cast<double>(static_cast<int>(v)) == v;
    const std::array<double, 3> c = integral ? lut[static_cast<std::size_t>(v)] : lab_of_gray(v);
    l[k] = c[0];
    a[k] = c[1];
    b[k] = c[2];
  }
}

/// SDSP's location prior exp(-(di^2 + dj^2) / sigma_d^2) at 256x256; piq's coordinates are
/// meshgrid * 256 + 1, i.e. index - 127.
cv::Mat location_prior() {
  cv::Mat prior(kSdspSide, kSdspSide, CV_64F);
  for (int i = 0; i < kSdspSide; ++i)
    for (int j = 0; j < kSdspSide; ++j) {
      const double di = i - (kSdspSide / 2 - 1.0), dj = j - (kSdspSide / 2 - 1.0);
      prior.at<double>(i, j) = std::exp(-(di * di + dj * dj) / (kSigmaD * kSigmaD));
    }
  return prior;
}

/// SDSP's log-Gabor transfer function at 256x256 (origin at [0, 0], zero outside radius 0.5).
cv::Mat sdsp_log_gabor() {
  cv::Mat lg(kSdspSide, kSdspSide, CV_64F);
  auto freq = [](int i) {
    return (((i + kSdspSide / 2) % kSdspSide) - kSdspSide / 2) / static_cast<double>(kSdspSide);
  };
  for (int i = 0; i < kSdspSide; ++i)
    for (int j = 0; j < kSdspSide; ++j) {
      const double r = std::sqrt(freq(i) * freq(i) + freq(j) * freq(j));
      const double lr = std::log(r / kOmega0);
      lg.at<double>(i, j) = r <= 0.5 ? std::exp(-lr * lr / (2.0 * kSigmaF * kSigmaF)) : 0.0;
    }
  lg.at<double>(0, 0) = 0.0;
  return lg;
}

/// Min-max normalisation (x - min) / (max - min + eps).
void normalise(cv::Mat& m) {
  double lo = 0, hi = 0;
  cv::minMaxLoc(m, &lo, &hi);
  m = (m - lo) / (hi - lo + kEps);
}

/// x^p for x >= 0, skipping the call for x = 1 (similarities of equal values: most pixels).
double power(double x, double p) { return x == 1.0 ? 1.0 : std::pow(x, p); }

/// piq's "complex power" of a real number: |x|^p cos(p * arg x), arg x = 0 for x >= 0, pi otherwise.
double real_power(double x, double p) {
  constexpr double kPi = 3.14159265358979323846;
  return x < 0.0 ? std::pow(-x, p) * std::cos(p * kPi) : power(x, p);
}

/// torch avg_pool2d(f) after replicate-padding one row on top and one column on the left, as
/// piq's vsi does when f >= 2.
cv::Mat vsi_pool(const cv::Mat& m, int f) {
  if (f == 1) return m;
  cv::Mat padded;
  cv::copyMakeBorder(m, padded, 1, 0, 1, 0, cv::BORDER_REPLICATE);
  return average_pool(padded, f);
}

}  // namespace

void sdsp_saliency(const cv::Mat& gray, cv::Mat& vs_out) {
  // The filter is real and even, so it maps real planes to real planes: two planes share one
  // complex transform (u + iv), and the L, a, b planes need two (L + ia, and b alone).
  // It is symmetric in (i, j), so it also serves the transposed spectrum layout. It is 0 at
  // frequency 0, so the planes' means can be removed first; the transforms then run in float
  // (their rounding scales with the planes' contrast; VSI changes < 1e-6, docs/metrics.md).
  static const std::vector<float> log_gabor = [] {
    const cv::Mat lg = sdsp_log_gabor();
    return std::vector<float>(lg.begin<double>(), lg.end<double>());
  }();
  static const cv::Mat prior = location_prior();
  const cv::Mat work = resize_bilinear(gray, kSdspSide, kSdspSide, false);
  thread_local std::array<cv::Mat, 3> lab;
  lab_planes(work, lab);
  const std::size_t n = static_cast<std::size_t>(kSdspSide) * kSdspSide;
  thread_local cv::Mat s_f, vs;
  s_f.create(kSdspSide, kSdspSide, CV_64F);
  s_f.setTo(0.0);
  thread_local std::vector<float> re, im;
  re.resize(n);
  im.resize(n);
  double* sf = s_f.ptr<double>();
  for (const auto& [u, v] : {std::pair{&lab[0], &lab[1]}, std::pair{&lab[2], static_cast<cv::Mat*>(nullptr)}}) {
    const double mu = cv::mean(*u)[0], mv = v ? cv::mean(*v)[0] : 0.0;
    const double* pu = u->ptr<double>();
    const double* pv = v ? v->ptr<double>() : nullptr;
    for (std::size_t k = 0; k < n; ++k) {
      re[k] = static_cast<float>(pu[k] - mu);
      im[k] = pv ? static_cast<float>(pv[k] - mv) : 0.0f;
    }
    dft2_transposed(re, im, kSdspSide, kSdspSide, false);
    dft2_transposed(re.data(), im.data(), log_gabor.data(), kSdspSide, kSdspSide, true, re.data(), im.data());
    // Squared band-passed values of both planes (the imaginary part is 0 for b alone, up to
    // rounding of a zero plane: it is left out).
    for (std::size_t k = 0; k < n; ++k) sf[k] += static_cast<double>(re[k]) * re[k];
    if (pv)
      for (std::size_t k = 0; k < n; ++k) sf[k] += static_cast<double>(im[k]) * im[k];
  }
  cv::sqrt(s_f, s_f);
  // Colour prior on the min-max normalised a and b planes.
  normalise(lab[1]);
  normalise(lab[2]);
  vs.create(kSdspSide, kSdspSide, CV_64F);
  const double *a = lab[1].ptr<double>(), *b = lab[2].ptr<double>();
  const double* d = prior.ptr<double>();
  double* o = vs.ptr<double>();
  for (std::size_t k = 0; k < n; ++k) {
    // exp(-t) < 2^-54 for t > 40, so 1 - exp(-t) rounds to 1, and it is exactly 0 for t = 0
    // (a and b at their minimum, as on a gray image's background): the call is skipped in
    // both cases without changing a bit.
    const double t = (a[k] * a[k] + b[k] * b[k]) / (kSigmaC * kSigmaC);
    const double s_c = t > 40.0 ? 1.0 : t == 0.0 ? 0.0 : 1.0 - std::exp(-t);
    o[k] = sf[k] * d[k] * s_c;
  }
  resize_bilinear(vs, gray.rows, gray.cols, true).copyTo(vs_out);
  normalise(vs_out);
}

namespace {

/// What VSI computes from one image alone, pooled: its saliency, the LMN planes' M and N, and
/// the gradient magnitude of L.
struct VsiSide {
  cv::Mat image;  ///< the image they were computed from
  cv::Mat vs, m, n, gm;
};

void vsi_side(const cv::Mat& g, int f, VsiSide& side) {
  cv::Mat vs;
  sdsp_saliency(g, vs);
  side.vs = vsi_pool(vs, f);
  // LMN of (v, v, v): L = 0.06 v + 0.63 v + 0.27 v, M = 0.30 v + 0.04 v - 0.35 v,
  // N = 0.34 v - 0.6 v + 0.17 v (piq's matrix applied to a gray pixel).
  std::array<cv::Mat, 3> p;
  for (auto& m : p) m.create(g.size(), CV_64F);
  const double* v = g.ptr<double>();
  double *l = p[0].ptr<double>(), *m = p[1].ptr<double>(), *n = p[2].ptr<double>();
  const std::size_t total = g.total();  // hoisted: cv::Mat::total is not inlined
  for (std::size_t k = 0; k < total; ++k) {
    l[k] = 0.06 * v[k] + 0.63 * v[k] + 0.27 * v[k];
    m[k] = 0.30 * v[k] + 0.04 * v[k] - 0.35 * v[k];
    n[k] = 0.34 * v[k] - 0.6 * v[k] + 0.17 * v[k];
  }
  scharr_magnitude(vsi_pool(p[0], f), side.gm);
  side.m = vsi_pool(p[1], f);
  side.n = vsi_pool(p[2], f);
}

}  // namespace

double vsi(const cv::Mat& ref, const cv::Mat& dist) {
  const int f = std::max(1, round_half_even(std::min(ref.rows, ref.cols) / 256.0));
  // The reference's side is kept per thread and reused while the reference stays the same (a
  // study's variants of one character); it comes from the reference alone, so reuse gives the
  // same bits.
  thread_local VsiSide reference, test;
  if (!same_pixels(reference.image, ref)) {
    vsi_side(ref, f, reference);
    ref.copyTo(reference.image);
  }
  vsi_side(dist, f, test);
  auto sim = [](double a, double b, double c) { return (2.0 * a * b + c) / (a * a + b * b + c); };
  const double *v1 = reference.vs.ptr<double>(), *v2 = test.vs.ptr<double>();
  const double *g1 = reference.gm.ptr<double>(), *g2 = test.gm.ptr<double>();
  const double *m1 = reference.m.ptr<double>(), *m2 = test.m.ptr<double>();
  const double *n1 = reference.n.ptr<double>(), *n2 = test.n.ptr<double>();
  double num = 0.0, den = 0.0;
  const std::size_t total = reference.vs.total();  // hoisted: cv::Mat::total is not inlined
  for (std::size_t k = 0; k < total; ++k) {
    const double s_c = sim(m1[k], m2[k], kC3) * sim(n1[k], n2[k], kC3);
    const double s = sim(v1[k], v2[k], kC1) * power(sim(g1[k], g2[k], kC2), kAlpha) * real_power(s_c, kBeta);
    const double vs_max = std::max(v1[k], v2[k]);
    num += s * vs_max;
    den += vs_max;
  }
  return (num + kEps) / (den + kEps);
}

}  // namespace inklearn::iqa
