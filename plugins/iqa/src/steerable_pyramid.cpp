#include "steerable_pyramid.hpp"

#include <utility>

#include "image_ops.hpp"

namespace inklearn::iqa {
namespace {

// Filter taps of sp5Filters.m (matlabPyrTools), as published there to 8 decimals.

/// lo0filt, 5x5 (symmetric).
const double kLo0[5][5] = {
    {0.00341614, -0.01551246, -0.03848215, -0.01551246, 0.00341614},
    {-0.01551246, 0.05586982, 0.15925570, 0.05586982, -0.01551246},
    {-0.03848215, 0.15925570, 0.40304148, 0.15925570, -0.03848215},
    {-0.01551246, 0.05586982, 0.15925570, 0.05586982, -0.01551246},
    {0.00341614, -0.01551246, -0.03848215, -0.01551246, 0.00341614}};

/// lofilt / 2, 9x9 (symmetric); sp5Filters defines lofilt = 2 * this table.
const double kLoHalf[9][9] = {
    {0.00085404, -0.00244917, -0.00387812, -0.00944432, -0.00962054, -0.00944432, -0.00387812, -0.00244917, 0.00085404},
    {-0.00244917, -0.00523281, -0.00661117, 0.00410600, 0.01002988, 0.00410600, -0.00661117, -0.00523281, -0.00244917},
    {-0.00387812, -0.00661117, 0.01396746, 0.03277038, 0.03981393, 0.03277038, 0.01396746, -0.00661117, -0.00387812},
    {-0.00944432, 0.00410600, 0.03277038, 0.06426333, 0.08169618, 0.06426333, 0.03277038, 0.00410600, -0.00944432},
    {-0.00962054, 0.01002988, 0.03981393, 0.08169618, 0.10096540, 0.08169618, 0.03981393, 0.01002988, -0.00962054},
    {-0.00944432, 0.00410600, 0.03277038, 0.06426333, 0.08169618, 0.06426333, 0.03277038, 0.00410600, -0.00944432},
    {-0.00387812, -0.00661117, 0.01396746, 0.03277038, 0.03981393, 0.03277038, 0.01396746, -0.00661117, -0.00387812},
    {-0.00244917, -0.00523281, -0.00661117, 0.00410600, 0.01002988, 0.00410600, -0.00661117, -0.00523281, -0.00244917},
    {0.00085404, -0.00244917, -0.00387812, -0.00944432, -0.00962054, -0.00944432, -0.00387812, -0.00244917, 0.00085404}};

/// Column 1 of bfilts read as a 7x7 correlation kernel (MATLAB reshape(bfilts(:,1), 7, 7)).
/// Column 4 of bfilts is exactly minus the transpose of this kernel.
const double kBand1[7][7] = {
    {0.00277643, -0.00986904, -0.01021852, 0.0, 0.01021852, 0.00986904, -0.00277643},
    {0.00496194, -0.00893064, -0.03075356, 0.0, 0.03075356, 0.00893064, -0.00496194},
    {0.01026699, 0.01189859, -0.08226445, 0.0, 0.08226445, -0.01189859, -0.01026699},
    {0.01455399, 0.02755155, -0.11732297, 0.0, 0.11732297, -0.02755155, -0.01455399},
    {0.01026699, 0.01189859, -0.08226445, 0.0, 0.08226445, -0.01189859, -0.01026699},
    {0.00496194, -0.00893064, -0.03075356, 0.0, 0.03075356, 0.00893064, -0.00496194},
    {0.00277643, -0.00986904, -0.01021852, 0.0, 0.01021852, 0.00986904, -0.00277643}};

struct Sp5Kernels {
  cv::Mat lo0, lo, band1, band4;
};

const Sp5Kernels& kernels() {
  static const Sp5Kernels k = [] {
    Sp5Kernels s;
    s.lo0 = cv::Mat(5, 5, CV_64F, const_cast<double*>(&kLo0[0][0])).clone();
    s.lo = cv::Mat(9, 9, CV_64F, const_cast<double*>(&kLoHalf[0][0])) * 2.0;
    s.band1 = cv::Mat(7, 7, CV_64F, const_cast<double*>(&kBand1[0][0])).clone();
    s.band4 = -s.band1.t();
    return s;
  }();
  return k;
}

}  // namespace

void steerable_pyramid_bands(const cv::Mat& image, std::vector<PyramidLevel>& levels) {
  const Sp5Kernels& k = kernels();
  levels.resize(kPyramidLevels);
  thread_local cv::Mat lo, next;
  correlate_reflect(image, k.lo0, lo);
  for (std::size_t level = 0; level < kPyramidLevels; ++level) {
    correlate_reflect(lo, k.band1, levels[level].band1);
    correlate_reflect(lo, k.band4, levels[level].band4);
    if (level + 1 < kPyramidLevels) {
      correlate_reflect(lo, k.lo, next, 2);
      std::swap(lo, next);
    }
  }
}

}  // namespace inklearn::iqa
