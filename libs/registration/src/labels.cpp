// Ink labelling by registered outlines, then nearest registered median (see labels.hpp).
#include "labels.hpp"

#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>

#include "inklearn/registration/registration.hpp"

namespace inklearn::registration::detail {
namespace {

// Nearest-median stroke of every pixel and its distance, by a labelled distance transform of the
// median points drawn as seeds.
struct NearestMedian {
  cv::Mat distance;  // CV_32F
  cv::Mat seed;      // CV_32S, seed label per pixel
  std::vector<int> stroke_of_seed;

  NearestMedian(const std::vector<Eigen::MatrixXd>& medians, int width, int height) {
    cv::Mat seeds(height, width, CV_8U, cv::Scalar(255));
    cv::Mat owner(height, width, CV_32S, cv::Scalar(-1));
    for (std::size_t s = 0; s < medians.size(); ++s) {
      for (Eigen::Index i = 0; i < medians[s].rows(); ++i) {
        const int c = static_cast<int>(std::floor(medians[s](i, 0)));
        const int r = static_cast<int>(std::floor(medians[s](i, 1)));
        if (c < 0 || r < 0 || c >= width || r >= height) continue;
        seeds.at<std::uint8_t>(r, c) = 0;
        owner.at<int>(r, c) = static_cast<int>(s);
      }
    }
    cv::distanceTransform(seeds, distance, seed, cv::DIST_L2, cv::DIST_MASK_5, cv::DIST_LABEL_PIXEL);
    double max_label = 0;
    cv::minMaxLoc(seed, nullptr, &max_label);
    stroke_of_seed.assign(static_cast<std::size_t>(max_label) + 1, -1);
    for (int r = 0; r < height; ++r) {
      for (int c = 0; c < width; ++c) {
        if (seeds.at<std::uint8_t>(r, c) == 0) {
          stroke_of_seed[static_cast<std::size_t>(seed.at<int>(r, c))] = owner.at<int>(r, c);
        }
      }
    }
  }
};

double squared_distance_to_points(const Eigen::MatrixXd& pts, double u, double v) {
  return ((pts.col(0).array() - u).square() + (pts.col(1).array() - v).square()).minCoeff();
}

}  // namespace

Labelling label_ink(const Ink& ink, const std::vector<glyph::Outline>& outlines,
                    const std::vector<Eigen::MatrixXd>& medians, double max_distance) {
  const int w = ink.mask.cols;
  const int h = ink.mask.rows;
  const std::size_t area = static_cast<std::size_t>(w) * h;
  std::vector<std::vector<std::uint8_t>> inside;
  inside.reserve(outlines.size());
  std::vector<std::uint8_t> count(area, 0);
  std::vector<int> first(area, -1);
  for (std::size_t s = 0; s < outlines.size(); ++s) {
    inside.push_back(glyph::inside_mask(outlines[s], w, h));
    for (std::size_t i = 0; i < area; ++i) {
      if (!inside.back()[i]) continue;
      if (count[i]++ == 0) first[i] = static_cast<int>(s);
    }
  }
  const NearestMedian nearest(medians, w, h);
  Labelling out;
  out.labels.assign(area, kPaper);
  out.stroke_pixels.assign(outlines.size(), 0);
  for (int r = 0; r < h; ++r) {
    const auto* m = ink.mask.ptr<std::uint8_t>(r);
    for (int c = 0; c < w; ++c) {
      const std::size_t i = static_cast<std::size_t>(r) * w + c;
      out.inside += count[i] > 0;
      if (!m[c]) continue;
      out.inside_ink += count[i] > 0;
      int label = kUnexplained;
      if (count[i] == 1) {
        label = first[i];
      } else if (count[i] == 0) {
        if (nearest.distance.at<float>(r, c) <= max_distance) {
          label = nearest.stroke_of_seed[static_cast<std::size_t>(nearest.seed.at<int>(r, c))];
        }
      } else {
        double best = std::numeric_limits<double>::infinity();
        for (std::size_t s = 0; s < outlines.size(); ++s) {
          if (!inside[s][i]) continue;
          const double d = squared_distance_to_points(medians[s], c + 0.5, r + 0.5);
          if (d < best) best = d, label = static_cast<int>(s);
        }
      }
      out.labels[i] = label;
      if (label >= 0) ++out.stroke_pixels[static_cast<std::size_t>(label)], ++out.explained;
    }
  }
  return out;
}

}  // namespace inklearn::registration::detail
