// Image and prior point sets (see points.hpp).
#include "points.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <opencv2/imgproc.hpp>

#include "inklearn/core/errors.hpp"
#include "inklearn/thinning/thinning.hpp"

namespace inklearn::registration::detail {
namespace {

double polyline_length(const Eigen::MatrixXd& p) {
  double len = 0;
  for (Eigen::Index i = 1; i < p.rows(); ++i) len += (p.row(i) - p.row(i - 1)).norm();
  return len;
}

double median_of(std::vector<float>& v) {
  if (v.empty()) return 1.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// Skeleton pixel centres of `mask` (image frame), thinned on its bounding box.
Points thin(const cv::Mat& mask) {
  // A margin of 2 px: thinning treats the box's edge as paper only where there is paper.
  const cv::Rect box =
      (cv::boundingRect(mask) + cv::Point(-2, -2) + cv::Size(4, 4)) & cv::Rect(0, 0, mask.cols, mask.rows);
  cv::Mat skeleton = mask(box).clone();
  thinning::thin(skeleton.data, skeleton.rows, skeleton.cols, static_cast<std::ptrdiff_t>(skeleton.step),
                 thinning::Method::ZhangSuen);
  std::vector<cv::Point> pixels;
  cv::findNonZero(skeleton, pixels);
  Points out(static_cast<Eigen::Index>(pixels.size()), 2);
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    out.row(static_cast<Eigen::Index>(i)) << box.x + pixels[i].x + 0.5, box.y + pixels[i].y + 0.5;
  }
  return out;
}

}  // namespace

Ink analyse_ink(const GrayImage& image, const Options& options) {
  const std::size_t area = static_cast<std::size_t>(image.width) * image.height;
  if (image.width <= 0 || image.height <= 0 || image.pixels.size() != area) {
    throw DataError("register_prior: the image is empty or its pixel count does not match " +
                    std::to_string(image.width) + " x " + std::to_string(image.height));
  }
  Ink ink;
  const cv::Mat gray(image.height, image.width, CV_8U, const_cast<std::uint8_t*>(image.pixels.data()));
  cv::threshold(gray, ink.mask, options.ink_threshold - 1, 255, cv::THRESH_BINARY_INV);
  ink.count = cv::countNonZero(ink.mask);
  const double share = static_cast<double>(ink.count) / static_cast<double>(area);
  if (share < options.min_ink_share) {
    throw DataError("register_prior: the image has no ink (" + std::to_string(ink.count) + " pixels darker than " +
                    std::to_string(options.ink_threshold) + ")");
  }
  if (share > options.max_ink_share) {
    throw DataError("register_prior: the image is mostly ink (" +
                    std::to_string(static_cast<int>(std::lround(100 * share))) +
                    " % of its pixels), not a character on paper; binarise it or invert it");
  }
  cv::Mat to_paper;
  cv::distanceTransform(ink.mask, to_paper, cv::DIST_L2, cv::DIST_MASK_3);
  cv::distanceTransform(~ink.mask, ink.to_ink, cv::DIST_L2, cv::DIST_MASK_3);
  ink.skeleton = thin(ink.mask);
  std::vector<float> widths;
  widths.reserve(static_cast<std::size_t>(ink.skeleton.rows()));
  for (Eigen::Index i = 0; i < ink.skeleton.rows(); ++i) {
    widths.push_back(to_paper.at<float>(static_cast<int>(ink.skeleton(i, 1)), static_cast<int>(ink.skeleton(i, 0))));
  }
  ink.half_width = std::max(1.0, median_of(widths));
  return ink;
}

Points skeleton_points(const Points& skeleton, int width, int height, int target) {
  const double cell = std::max(1.0, static_cast<double>(skeleton.rows()) / std::max(1, target));
  const int gw = static_cast<int>(std::ceil(width / cell)) + 1;
  const int gh = static_cast<int>(std::ceil(height / cell)) + 1;
  std::vector<std::uint8_t> taken(static_cast<std::size_t>(gw) * gh, 0);
  Points out(skeleton.rows(), 2);
  Eigen::Index n = 0;
  for (Eigen::Index i = 0; i < skeleton.rows(); ++i) {
    const auto key =
        static_cast<std::size_t>(skeleton(i, 1) / cell) * gw + static_cast<std::size_t>(skeleton(i, 0) / cell);
    if (taken[key]) continue;
    taken[key] = 1;
    out.row(n++) = skeleton.row(i);
  }
  out.conservativeResize(n, 2);
  return out;
}

Eigen::MatrixXd resample(const Eigen::MatrixXd& polyline, double spacing) {
  const double len = polyline_length(polyline);
  const int pieces = std::max(1, static_cast<int>(std::ceil(len / spacing)));
  Eigen::MatrixXd out(pieces + 1, 2);
  Eigen::Index seg = 1;
  double seg_start = 0;
  for (int i = 0; i <= pieces; ++i) {
    const double s = len * i / pieces;
    while (seg + 1 < polyline.rows() && seg_start + (polyline.row(seg) - polyline.row(seg - 1)).norm() < s) {
      seg_start += (polyline.row(seg) - polyline.row(seg - 1)).norm();
      ++seg;
    }
    const double seg_len = (polyline.row(seg) - polyline.row(seg - 1)).norm();
    const double f = seg_len > 0 ? std::clamp((s - seg_start) / seg_len, 0.0, 1.0) : 0.0;
    out.row(i) = (1 - f) * polyline.row(seg - 1) + f * polyline.row(seg);
  }
  return out;
}

PriorPoints prior_points(const std::vector<Eigen::MatrixXd>& medians, int target) {
  double total = 0;
  for (const auto& m : medians) total += polyline_length(m);
  const double spacing = std::max(1e-6, total / std::max(1, target));
  PriorPoints out;
  std::vector<Eigen::MatrixXd> parts;
  Eigen::Index n = 0;
  for (const auto& m : medians) {
    parts.push_back(resample(m, spacing));
    n += parts.back().rows();
  }
  out.points.resize(n, 2);
  Eigen::Index row = 0;
  for (std::size_t s = 0; s < parts.size(); ++s) {
    out.points.middleRows(row, parts[s].rows()) = parts[s];
    row += parts[s].rows();
    out.stroke.insert(out.stroke.end(), static_cast<std::size_t>(parts[s].rows()), static_cast<int>(s));
  }
  return out;
}

}  // namespace inklearn::registration::detail
