#include "fft.hpp"

namespace inklearn::iqa {

cv::Mat forward_dft(const cv::Mat& image) {
  CV_Assert(image.type() == CV_64F);
  cv::Mat spectrum;
  cv::dft(image, spectrum, cv::DFT_COMPLEX_OUTPUT);
  return spectrum;
}

void inverse_dft_filtered(const cv::Mat& spectrum, const cv::Mat& filter, cv::Mat& out) {
  CV_Assert(spectrum.type() == CV_64FC2 && filter.type() == CV_64F && spectrum.size() == filter.size());
  cv::Mat product(spectrum.size(), CV_64FC2);
  const std::size_t n = spectrum.total();
  const auto* s = spectrum.ptr<cv::Vec2d>();
  const double* f = filter.ptr<double>();
  auto* p = product.ptr<cv::Vec2d>();
  for (std::size_t k = 0; k < n; ++k) p[k] = s[k] * f[k];
  cv::dft(product, out, cv::DFT_INVERSE | cv::DFT_SCALE);
}

cv::Mat inverse_dft_real_part(const cv::Mat& spectrum) {
  CV_Assert(spectrum.type() == CV_64F);
  cv::Mat planes[] = {spectrum, cv::Mat::zeros(spectrum.size(), CV_64F)};
  cv::Mat complex, result;
  cv::merge(planes, 2, complex);
  cv::dft(complex, result, cv::DFT_INVERSE | cv::DFT_SCALE);
  cv::Mat real;
  cv::extractChannel(result, real, 0);
  return real;
}

}  // namespace inklearn::iqa
