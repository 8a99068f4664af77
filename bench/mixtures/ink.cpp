#include "ink.hpp"

#include <cmath>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

#include "inklearn/core/rng.hpp"

namespace inklearn::bench {

Eigen::MatrixXd ink_pixels(const std::string& png) {
  const cv::Mat im = cv::imread(png, cv::IMREAD_GRAYSCALE);
  if (im.empty()) throw std::runtime_error("cannot read image " + png);
  Eigen::Index n = 0;
  for (int r = 0; r < im.rows; ++r)
    for (int c = 0; c < im.cols; ++c) n += im.at<std::uint8_t>(r, c) < 128 ? 1 : 0;
  Eigen::MatrixXd X(n, 2);
  n = 0;
  for (int r = 0; r < im.rows; ++r)
    for (int c = 0; c < im.cols; ++c)
      if (im.at<std::uint8_t>(r, c) < 128) {
        X(n, 0) = c;
        X(n, 1) = r;
        ++n;
      }
  return X;
}

Eigen::MatrixXd s_curve(int n, std::uint64_t seed) {
  constexpr double kPi = 3.14159265358979323846;
  Rng rng(seed);
  Eigen::MatrixXd X(n, 2);
  for (int i = 0; i < n; ++i) {  // v = 128 + 50 sin(2 pi u / 240): one period is an S of two arcs
    const double u = 8.0 + 240.0 * rng.uniform();
    const double slope = 50.0 * 2.0 * kPi / 240.0 * std::cos(2.0 * kPi * (u - 8.0) / 240.0);
    const double offset = 2.0 * rng.normal() / std::sqrt(1.0 + slope * slope);
    X(i, 0) = u - slope * offset;
    X(i, 1) = 128.0 + 50.0 * std::sin(2.0 * kPi * (u - 8.0) / 240.0) + offset;
  }
  return X;
}

}  // namespace inklearn::bench
