#include "vsi.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "fft.hpp"
#include "image_ops.hpp"

namespace inklearn::iqa {
namespace {

constexpr int kSdspSide = 256;  // SDSP works at 256x256 whatever the input size
constexpr double kOmega0 = 0.021, kSigmaF = 1.34, kSigmaD = 145.0, kSigmaC = 0.001;
constexpr double kC1 = 1.27, kC2 = 386.0, kC3 = 130.0, kAlpha = 0.4, kBeta = 0.02;
constexpr double kEps = std::numeric_limits<double>::epsilon();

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
      out.at<double>(y, x) =
          (1.0 - ly) * ((1.0 - lx) * src.at<double>(y0, x0) + lx * src.at<double>(y0, x1)) +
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

/// The three CIELAB planes of a gray image (a lookup table serves the 256 integral levels).
std::array<cv::Mat, 3> lab_planes(const cv::Mat& gray) {
  static const auto lut = [] {
    std::array<std::array<double, 3>, 256> t{};
    for (int v = 0; v < 256; ++v) t[static_cast<std::size_t>(v)] = lab_of_gray(v);
    return t;
  }();
  std::array<cv::Mat, 3> lab;
  for (auto& m : lab) m.create(gray.size(), CV_64F);
  for (std::size_t k = 0; k < gray.total(); ++k) {
    const double v = gray.ptr<double>()[k];
    const bool integral = v >= 0.0 && v <= 255.0 && v == std::floor(v);
    const std::array<double, 3> c = integral ? lut[static_cast<std::size_t>(v)] : lab_of_gray(v);
    for (int ch = 0; ch < 3; ++ch) lab[static_cast<std::size_t>(ch)].ptr<double>()[k] = c[static_cast<std::size_t>(ch)];
  }
  return lab;
}

/// SDSP's log-Gabor transfer function at 256x256 (origin at [0, 0], zero outside radius 0.5).
cv::Mat sdsp_log_gabor() {
  cv::Mat lg(kSdspSide, kSdspSide, CV_64F);
  auto freq = [](int i) { return (((i + kSdspSide / 2) % kSdspSide) - kSdspSide / 2) / static_cast<double>(kSdspSide); };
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

/// piq's "complex power" of a real number: |x|^p cos(p * arg x).
double real_power(double x, double p) { return std::pow(std::abs(x), p) * std::cos(p * std::atan2(0.0, x)); }

/// torch avg_pool2d(f) after replicate-padding one row on top and one column on the left, as
/// piq's vsi does when f >= 2.
cv::Mat vsi_pool(const cv::Mat& m, int f) {
  if (f == 1) return m;
  cv::Mat padded;
  cv::copyMakeBorder(m, padded, 1, 0, 1, 0, cv::BORDER_REPLICATE);
  return average_pool(padded, f);
}

}  // namespace

cv::Mat sdsp_saliency(const cv::Mat& gray) {
  static const cv::Mat log_gabor = sdsp_log_gabor();
  const cv::Mat work = resize_bilinear(gray, kSdspSide, kSdspSide, false);
  std::array<cv::Mat, 3> lab = lab_planes(work);
  // Frequency prior: magnitude of the band-passed L, a, b planes.
  cv::Mat s_f(work.size(), CV_64F, cv::Scalar(0)), response;
  for (const cv::Mat& plane : lab) {
    inverse_dft_filtered(forward_dft(plane), log_gabor, response);
    const auto* c = response.ptr<cv::Vec2d>();
    double* s = s_f.ptr<double>();
    for (std::size_t k = 0; k < work.total(); ++k) s[k] += c[k][0] * c[k][0];
  }
  cv::sqrt(s_f, s_f);
  // Colour prior on the min-max normalised a and b planes.
  normalise(lab[1]);
  normalise(lab[2]);
  cv::Mat vs(work.size(), CV_64F);
  for (int i = 0; i < kSdspSide; ++i)
    for (int j = 0; j < kSdspSide; ++j) {
      const double a = lab[1].at<double>(i, j), b = lab[2].at<double>(i, j);
      const double s_c = 1.0 - std::exp(-(a * a + b * b) / (kSigmaC * kSigmaC));
      // Location prior; piq's coordinates are meshgrid * 256 + 1, i.e. index - 127.
      const double di = i - (kSdspSide / 2 - 1.0), dj = j - (kSdspSide / 2 - 1.0);
      const double s_d = std::exp(-(di * di + dj * dj) / (kSigmaD * kSigmaD));
      vs.at<double>(i, j) = s_f.at<double>(i, j) * s_d * s_c;
    }
  cv::Mat out = resize_bilinear(vs, gray.rows, gray.cols, true).clone();
  normalise(out);
  return out;
}

double vsi(const cv::Mat& ref, const cv::Mat& dist) {
  const int f = std::max(1, round_half_even(std::min(ref.rows, ref.cols) / 256.0));
  const cv::Mat vs1 = vsi_pool(sdsp_saliency(ref), f), vs2 = vsi_pool(sdsp_saliency(dist), f);
  // LMN of (v, v, v): L = (0.06 + 0.63 + 0.27) v, M = (0.30 + 0.04 - 0.35) v, N = (0.34 - 0.6 + 0.17) v.
  auto lmn = [f](const cv::Mat& g) {
    std::array<cv::Mat, 3> p = {0.06 * g + 0.63 * g + 0.27 * g, 0.30 * g + 0.04 * g - 0.35 * g,
                                0.34 * g - 0.6 * g + 0.17 * g};
    for (auto& m : p) m = vsi_pool(m, f);
    return p;
  };
  const auto lmn1 = lmn(ref), lmn2 = lmn(dist);
  const cv::Mat gm1 = scharr_magnitude(lmn1[0]), gm2 = scharr_magnitude(lmn2[0]);
  cv::Mat s_vs, s_gm, s_m, s_n;
  similarity_map(vs1, vs2, kC1, s_vs);
  similarity_map(gm1, gm2, kC2, s_gm);
  similarity_map(lmn1[1], lmn2[1], kC3, s_m);
  similarity_map(lmn1[2], lmn2[2], kC3, s_n);
  double num = 0.0, den = 0.0;
  for (std::size_t k = 0; k < vs1.total(); ++k) {
    const double s_c = s_m.ptr<double>()[k] * s_n.ptr<double>()[k];
    const double s = s_vs.ptr<double>()[k] * std::pow(s_gm.ptr<double>()[k], kAlpha) * real_power(s_c, kBeta);
    const double vs_max = std::max(vs1.ptr<double>()[k], vs2.ptr<double>()[k]);
    num += s * vs_max;
    den += vs_max;
  }
  return (num + kEps) / (den + kEps);
}

}  // namespace inklearn::iqa
