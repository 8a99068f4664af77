// inklearn::thinning::thin against OpenCV ximgproc's thinning, pixel for pixel.
#include <catch2/catch.hpp>

#include <opencv2/imgproc.hpp>
#include <opencv2/ximgproc.hpp>
#include <random>

#include "inklearn/thinning/thinning.hpp"

namespace th = inklearn::thinning;

namespace {

// Thins `mask` (8-bit, any stride) both ways and returns how many pixels differ.
int differences(const cv::Mat& mask, th::Method method) {
  cv::Mat expected;
  cv::ximgproc::thinning(mask, expected,
                         method == th::Method::ZhangSuen ? cv::ximgproc::THINNING_ZHANGSUEN
                                                         : cv::ximgproc::THINNING_GUOHALL);
  cv::Mat ours = mask.clone();
  th::thin(ours.data, ours.rows, ours.cols, static_cast<std::ptrdiff_t>(ours.step), method);
  return cv::countNonZero(ours != expected);
}

// Thick strokes (lines, arcs, dots) on paper, like a character's ink.
cv::Mat strokes(std::mt19937& rng, int rows, int cols) {
  cv::Mat m(rows, cols, CV_8UC1, cv::Scalar(0));
  std::uniform_int_distribution<int> x(-5, cols + 5), y(-5, rows + 5), width(1, 14), count(1, 8);
  for (int k = count(rng); k > 0; --k) {
    const cv::Point a(x(rng), y(rng)), b(x(rng), y(rng));
    if (k % 3 == 0)
      cv::ellipse(m, a, cv::Size(1 + x(rng) / 3, 1 + y(rng) / 3), x(rng), 0, 10 + x(rng), cv::Scalar(255), width(rng));
    else
      cv::line(m, a, b, cv::Scalar(255), width(rng), k % 2 ? cv::LINE_AA : cv::LINE_8);
  }
  return m;
}

}  // namespace

TEST_CASE("thin: the same skeleton as ximgproc on stroke images, both methods", "[thinning]") {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 60; ++trial) {
    const cv::Mat m = strokes(rng, 40 + trial * 3, 50 + (trial * 7) % 90);
    INFO("trial " << trial);
    REQUIRE(cv::countNonZero(m) > 0);
    CHECK(differences(m, th::Method::ZhangSuen) == 0);
    CHECK(differences(m, th::Method::GuoHall) == 0);
  }
}

TEST_CASE("thin: the same as ximgproc on noise, gray levels and the image's edge", "[thinning]") {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> level(0, 255);
  for (int trial = 0; trial < 20; ++trial) {
    // Gray noise: 127 is paper and 128 ink for both (OpenCV divides by 255 and rounds).
    cv::Mat noise(30 + trial, 41, CV_8UC1);
    for (int r = 0; r < noise.rows; ++r)
      for (int c = 0; c < noise.cols; ++c) noise.at<std::uint8_t>(r, c) = static_cast<std::uint8_t>(level(rng));
    INFO("trial " << trial);
    CHECK(differences(noise, th::Method::ZhangSuen) == 0);
    CHECK(differences(noise, th::Method::GuoHall) == 0);
    // Solid blocks touching the edge: edge pixels stay, as neighbours they shape the rest.
    cv::Mat block(20 + trial, 25, CV_8UC1, cv::Scalar(0));
    block(cv::Rect(0, trial % 7, 12 + trial % 9, 10)).setTo(255);
    CHECK(differences(block, th::Method::ZhangSuen) == 0);
    CHECK(differences(block, th::Method::GuoHall) == 0);
  }
  const cv::Mat level_127(9, 9, CV_8UC1, cv::Scalar(127)), level_128(9, 9, CV_8UC1, cv::Scalar(128));
  CHECK(differences(level_127, th::Method::ZhangSuen) == 0);
  CHECK(differences(level_128, th::Method::ZhangSuen) == 0);
}

TEST_CASE("thin: a sub-image with its parent's stride, and images too small to thin", "[thinning]") {
  std::mt19937 rng(3);
  const cv::Mat big = strokes(rng, 120, 160);
  const cv::Mat roi = big(cv::Rect(13, 17, 101, 77));  // not contiguous
  REQUIRE_FALSE(roi.isContinuous());
  CHECK(differences(roi, th::Method::ZhangSuen) == 0);
  CHECK(differences(roi, th::Method::GuoHall) == 0);
  for (const cv::Size s : {cv::Size(1, 1), cv::Size(2, 5), cv::Size(3, 3), cv::Size(7, 2)}) {
    const cv::Mat full(s, CV_8UC1, cv::Scalar(255));
    CHECK(differences(full, th::Method::ZhangSuen) == 0);
    CHECK(differences(full, th::Method::GuoHall) == 0);
  }
}

TEST_CASE("thin: a thick bar becomes a one-pixel line along its middle", "[thinning]") {
  // A known answer without OpenCV: a 7-pixel-high bar thins to a horizontal line of one row.
  std::vector<std::uint8_t> m(15 * 40, 0);
  for (int r = 4; r <= 10; ++r)
    for (int c = 5; c <= 34; ++c) m[static_cast<std::size_t>(r * 40 + c)] = 255;
  th::thin(m.data(), 15, 40, 40, th::Method::ZhangSuen);
  int rows_with_ink = 0, ink = 0;
  for (int r = 0; r < 15; ++r) {
    int n = 0;
    for (int c = 0; c < 40; ++c) n += m[static_cast<std::size_t>(r * 40 + c)] == 255;
    rows_with_ink += n > 0;
    ink += n;
  }
  CHECK(rows_with_ink == 1);
  CHECK(ink >= 20);
  CHECK(ink <= 30);
}
