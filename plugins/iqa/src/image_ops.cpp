#include "image_ops.hpp"

#include <cfenv>
#include <cmath>
#include <cstring>

#include <opencv2/imgproc.hpp>

namespace inklearn::iqa {

cv::Mat view_u8(const GrayImage& im) {
  return cv::Mat(im.height, im.width, CV_8U, const_cast<std::uint8_t*>(im.pixels.data()));
}

void to_double(const GrayImage& im, cv::Mat& out) { view_u8(im).convertTo(out, CV_64F); }

cv::Mat plane(std::vector<double>& buffer, int rows, int cols) {
  const std::size_t n = static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols);
  if (buffer.size() < n) buffer.resize(n);
  return cv::Mat(rows, cols, CV_64F, buffer.data());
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

bool same_pixels(const cv::Mat& a, const cv::Mat& b) {
  return !a.empty() && a.size() == b.size() && a.type() == b.type() &&
         std::memcmp(a.data, b.data, a.total() * a.elemSize()) == 0;
}

int round_half_even(double x) {
  const int saved = std::fegetround();
  std::fesetround(FE_TONEAREST);
  const double r = std::nearbyint(x);
  std::fesetround(saved);
  return static_cast<int>(r);
}

}  // namespace inklearn::iqa
