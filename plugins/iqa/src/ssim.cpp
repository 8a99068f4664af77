#include "ssim.hpp"

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "image_ops.hpp"
#include "inklearn/core/errors.hpp"
#include "inklearn/simd/clones.hpp"

namespace inklearn::iqa {
namespace {

constexpr int kRadius = 5;  // int(3.5 * 1.5 + 0.5): scipy's truncate rule
constexpr int kTaps = 2 * kRadius + 1;

/// The normalised 1-D Gaussian window (scipy.ndimage's _gaussian_kernel1d, sigma 1.5).
std::array<double, kTaps> gaussian_window() {
  std::array<double, kTaps> w{};
  double sum = 0.0;
  for (int i = 0; i < kTaps; ++i) {
    const double x = i - kRadius;
    w[static_cast<std::size_t>(i)] = std::exp(-0.5 / (1.5 * 1.5) * x * x);
    sum += w[static_cast<std::size_t>(i)];
  }
  for (double& v : w) v /= sum;
  return w;
}

}  // namespace

namespace detail {

/// Separable Gaussian filtering restricted to the valid region: (rows-10) x (cols-10), into `out`.
INKLEARN_SIMD_CLONES
void filter_valid(const cv::Mat& src, const std::array<double, kTaps>& w, cv::Mat& out) {
  const int hv = src.rows - 2 * kRadius, wv = src.cols - 2 * kRadius;
  thread_local cv::Mat horizontal;
  horizontal.create(src.rows, wv, CV_64F);
  for (int y = 0; y < src.rows; ++y) {
    const double* in = src.ptr<double>(y);
    double* o = horizontal.ptr<double>(y);
    for (int x = 0; x < wv; ++x) o[x] = w[0] * in[x];
    for (int j = 1; j < kTaps; ++j) {
      const double k = w[static_cast<std::size_t>(j)];
      for (int x = 0; x < wv; ++x) o[x] += k * in[x + j];
    }
  }
  out.create(hv, wv, CV_64F);
  for (int y = 0; y < hv; ++y) {
    double* o = out.ptr<double>(y);
    const double* first = horizontal.ptr<double>(y);
    for (int x = 0; x < wv; ++x) o[x] = w[0] * first[x];
    for (int i = 1; i < kTaps; ++i) {
      const double k = w[static_cast<std::size_t>(i)];
      const double* in = horizontal.ptr<double>(y + i);
      for (int x = 0; x < wv; ++x) o[x] += k * in[x];
    }
  }
}

}  // namespace detail

namespace {

/// MATLAB ssim.m downsampling: f x f mean filter with 'symmetric' borders, anchor
/// floor((f+1)/2) (1-based), then every f-th row and column from the first.
cv::Mat matlab_downsample(const cv::Mat& src, int f) {
  const int anchor = (f + 1) / 2 - 1;
  auto reflect = [](int i, int n) { return i < 0 ? -i - 1 : (i >= n ? 2 * n - i - 1 : i); };
  cv::Mat out((src.rows + f - 1) / f, (src.cols + f - 1) / f, CV_64F);
  const double scale = 1.0 / (static_cast<double>(f) * f);
  for (int yo = 0; yo < out.rows; ++yo)
    for (int xo = 0; xo < out.cols; ++xo) {
      double s = 0.0;
      for (int i = 0; i < f; ++i)
        for (int j = 0; j < f; ++j)
          s += src.at<double>(reflect(yo * f - anchor + i, src.rows), reflect(xo * f - anchor + j, src.cols));
      out.at<double>(yo, xo) = s * scale;
    }
  return out;
}

}  // namespace

double ssim(const cv::Mat& ref_in, const cv::Mat& dist_in) {
  const int f = std::max(1, static_cast<int>(std::round(std::min(ref_in.rows, ref_in.cols) / 256.0)));
  const cv::Mat x = f > 1 ? matlab_downsample(ref_in, f) : ref_in;
  const cv::Mat y = f > 1 ? matlab_downsample(dist_in, f) : dist_in;
  if (x.rows < kSsimMinSide || x.cols < kSsimMinSide)
    throw DataError("SSIM needs images of at least " + std::to_string(kSsimMinSide) + "x" +
                    std::to_string(kSsimMinSide) + " pixels (after downsampling), got " + std::to_string(x.cols) + "x" +
                    std::to_string(x.rows));
  static const std::array<double, kTaps> w = gaussian_window();
  // The reference's local mean and second moment are kept per thread for the next pair with the
  // same reference (a study's variants of one character compare with one demonstration); they
  // come from the reference alone, so a kept pair has the same bits as a new one.
  struct ReferenceSide {
    cv::Mat image, ux, uxx;
  };
  thread_local ReferenceSide reference;
  thread_local cv::Mat uy, uyy, uxy, product;
  if (!same_pixels(reference.image, x)) {
    detail::filter_valid(x, w, reference.ux);
    cv::multiply(x, x, product);
    detail::filter_valid(product, w, reference.uxx);
    x.copyTo(reference.image);
  }
  const cv::Mat& ux = reference.ux;
  const cv::Mat& uxx = reference.uxx;
  detail::filter_valid(y, w, uy);
  cv::multiply(y, y, product);
  detail::filter_valid(product, w, uyy);
  cv::multiply(x, y, product);
  detail::filter_valid(product, w, uxy);
  constexpr double c1 = (0.01 * 255.0) * (0.01 * 255.0), c2 = (0.03 * 255.0) * (0.03 * 255.0);
  double sum = 0.0;
  for (int r = 0; r < ux.rows; ++r) {
    const double *mx = ux.ptr<double>(r), *my = uy.ptr<double>(r);
    const double *sxx = uxx.ptr<double>(r), *syy = uyy.ptr<double>(r), *sxy = uxy.ptr<double>(r);
    double row = 0.0;
    for (int c = 0; c < ux.cols; ++c) {
      const double vx = sxx[c] - mx[c] * mx[c], vy = syy[c] - my[c] * my[c], vxy = sxy[c] - mx[c] * my[c];
      row += ((2.0 * mx[c] * my[c] + c1) * (2.0 * vxy + c2)) / ((mx[c] * mx[c] + my[c] * my[c] + c1) * (vx + vy + c2));
    }
    sum += row;
  }
  return sum / static_cast<double>(ux.total());
}

}  // namespace inklearn::iqa
