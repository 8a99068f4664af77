#include "pixel_metrics.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace inklearn::iqa {

double mean_squared_error(const cv::Mat& ref, const cv::Mat& dist) {
  CV_Assert(ref.type() == CV_8U && dist.type() == CV_8U && ref.size() == dist.size());
  // Integer sum of squares: exact for any image of fewer than 2^47 pixels.
  std::int64_t sum = 0;
  for (int y = 0; y < ref.rows; ++y) {
    const std::uint8_t* a = ref.ptr<std::uint8_t>(y);
    const std::uint8_t* b = dist.ptr<std::uint8_t>(y);
    std::int64_t row = 0;
    for (int x = 0; x < ref.cols; ++x) {
      const int d = static_cast<int>(a[x]) - static_cast<int>(b[x]);
      row += d * d;
    }
    sum += row;
  }
  return static_cast<double>(sum) / static_cast<double>(ref.total());
}

double psnr(const cv::Mat& ref, const cv::Mat& dist) {
  const double mse = mean_squared_error(ref, dist);
  if (mse == 0.0) return std::numeric_limits<double>::infinity();
  return 10.0 * std::log10(255.0 * 255.0 / mse);
}

double variation_of_information(const cv::Mat& ref, const cv::Mat& dist) {
  CV_Assert(ref.type() == CV_8U && dist.type() == CV_8U && ref.size() == dist.size());
  std::vector<std::uint32_t> joint(256 * 256, 0);
  std::array<std::uint32_t, 256> count_r{}, count_d{};
  for (int y = 0; y < ref.rows; ++y) {
    const std::uint8_t* a = ref.ptr<std::uint8_t>(y);
    const std::uint8_t* b = dist.ptr<std::uint8_t>(y);
    for (int x = 0; x < ref.cols; ++x) {
      ++joint[static_cast<std::size_t>(a[x]) * 256 + b[x]];
      ++count_r[a[x]];
      ++count_d[b[x]];
    }
  }
  // H(R|D) + H(D|R) = -sum p_rd [log2(p_rd / p_d) + log2(p_rd / p_r)]; counts cancel the 1/N.
  const double n = static_cast<double>(ref.total());
  double vi = 0.0;
  for (int r = 0; r < 256; ++r)
    for (int d = 0; d < 256; ++d) {
      const std::uint32_t c = joint[static_cast<std::size_t>(r) * 256 + static_cast<std::size_t>(d)];
      if (c == 0) continue;
      const double nc = static_cast<double>(c);
      vi -=
          nc / n *
          (std::log2(nc / count_d[static_cast<std::size_t>(d)]) + std::log2(nc / count_r[static_cast<std::size_t>(r)]));
    }
  return vi;
}

}  // namespace inklearn::iqa
