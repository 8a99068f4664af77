#pragma once
/// \file ssim.hpp
/// SSIM of Wang, Bovik, Sheikh & Simoncelli (2004), the variant of docs/metrics.md: 11x11
/// Gaussian window (sigma 1.5, truncated at 3.5 sigma), K1 = 0.01, K2 = 0.03, L = 255,
/// population covariances, mean over the valid region (windows fully inside the image), after
/// the MATLAB downsampling rule f = max(1, round(min(H, W) / 256)).
#include <opencv2/core.hpp>

namespace inklearn::iqa {

/// Smallest side SSIM accepts (after downsampling): one full window.
inline constexpr int kSsimMinSide = 11;

/// Mean SSIM of two CV_64F images (0..255) of equal size. \throws DataError when an image side
/// (after downsampling) is below kSsimMinSide.
double ssim(const cv::Mat& ref, const cv::Mat& dist);

}  // namespace inklearn::iqa
