#include "image_ops.hpp"

#include <cfenv>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "simd.hpp"

namespace inklearn::iqa {

cv::Mat view_u8(const GrayImage& im) {
  return cv::Mat(im.height, im.width, CV_8U, const_cast<std::uint8_t*>(im.pixels.data()));
}

void to_double(const GrayImage& im, cv::Mat& out) { view_u8(im).convertTo(out, CV_64F); }

INKLEARN_IQA_CLONES
void correlate_reflect(const cv::Mat& src, const cv::Mat& kernel, cv::Mat& out, int step) {
  CV_Assert(src.type() == CV_64F && kernel.type() == CV_64F && kernel.rows % 2 == 1 && kernel.cols % 2 == 1);
  CV_Assert(out.data != src.data);
  const int ry = kernel.rows / 2, rx = kernel.cols / 2;
  thread_local cv::Mat padded;
  thread_local std::vector<double> acc;
  cv::copyMakeBorder(src, padded, ry, ry, rx, rx, cv::BORDER_REFLECT_101);
  const int width = src.cols;
  out.create((src.rows + step - 1) / step, (src.cols + step - 1) / step, CV_64F);
  acc.resize(static_cast<std::size_t>(width));
  double* a = acc.data();
  for (int yo = 0; yo < out.rows; ++yo) {
    std::fill(acc.begin(), acc.end(), 0.0);
    for (int i = 0; i < kernel.rows; ++i) {
      const double* k = kernel.ptr<double>(i);
      const double* in = padded.ptr<double>(yo * step + i);
      for (int j = 0; j < kernel.cols; ++j) {
        const double w = k[j];
        const double* p = in + j;
        for (int x = 0; x < width; ++x) a[x] += w * p[x];
      }
    }
    double* o = out.ptr<double>(yo);
    for (int xo = 0; xo < out.cols; ++xo) o[xo] = a[static_cast<std::size_t>(xo * step)];
  }
}

void scharr_magnitude(const cv::Mat& src, cv::Mat& out) {
  CV_Assert(src.type() == CV_64F);
  thread_local cv::Mat p;
  cv::copyMakeBorder(src, p, 1, 1, 1, 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  out.create(src.size(), CV_64F);
  for (int y = 0; y < src.rows; ++y) {
    const double* a = p.ptr<double>(y);
    const double* b = p.ptr<double>(y + 1);
    const double* c = p.ptr<double>(y + 2);
    double* o = out.ptr<double>(y);
    for (int x = 0; x < src.cols; ++x) {
      const double gx = (3.0 * (a[x + 2] - a[x]) + 10.0 * (b[x + 2] - b[x]) + 3.0 * (c[x + 2] - c[x])) / 16.0;
      const double gy = (3.0 * (c[x] - a[x]) + 10.0 * (c[x + 1] - a[x + 1]) + 3.0 * (c[x + 2] - a[x + 2])) / 16.0;
      o[x] = std::sqrt(gx * gx + gy * gy);
    }
  }
}

cv::Mat average_pool(const cv::Mat& src, int f) {
  if (f == 1) return src;
  cv::Mat out(src.rows / f, src.cols / f, CV_64F);
  const double scale = 1.0 / (static_cast<double>(f) * f);
  for (int y = 0; y < out.rows; ++y)
    for (int x = 0; x < out.cols; ++x) {
      double s = 0.0;
      for (int i = 0; i < f; ++i)
        for (int j = 0; j < f; ++j) s += src.at<double>(y * f + i, x * f + j);
      out.at<double>(y, x) = s * scale;
    }
  return out;
}

int round_half_even(double x) {
  const int saved = std::fegetround();
  std::fesetround(FE_TONEAREST);
  const double r = std::nearbyint(x);
  std::fesetround(saved);
  return static_cast<int>(r);
}

}  // namespace inklearn::iqa
