#pragma once
/// \file steerable_pyramid.hpp
/// The parts of Simoncelli's steerable pyramid (matlabPyrTools buildSpyr with sp5Filters,
/// 'reflect1' edges) that VIF and IFC use: at each of 4 levels, orientation bands 1 and 4 of 6.
#include <array>
#include <vector>

#include <opencv2/core.hpp>

namespace inklearn::iqa {

inline constexpr int kPyramidLevels = 4;

/// Bands 1 and 4 of one pyramid level (level 1 = finest, full resolution).
struct PyramidLevel {
  cv::Mat band1;
  cv::Mat band4;
};

/// Builds levels 1..4 of the sp5 steerable pyramid of a CV_64F image: lo = lo0filt * image,
/// then per level the oriented bands of lo and lo = (lofilt * lo) downsampled by 2.
/// The high-pass residual and the final low-pass are not computed. `levels` is resized to 4; its
/// matrices are reused when they already have the right sizes.
void steerable_pyramid_bands(const cv::Mat& image, std::vector<PyramidLevel>& levels);

}  // namespace inklearn::iqa
