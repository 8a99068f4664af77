#pragma once
/// \file information_fidelity.hpp
/// VIF (Sheikh & Bovik 2006, LIVE vifvec.m) and IFC (Sheikh, Bovik & de Veciana 2005, LIVE
/// ifcvec.m) in the wavelet domain: sp5 steerable pyramid, 4 levels, subbands [4 7 10 13 16 19
/// 22 25] of the release code (bands 1 and 4 of every level), Gaussian scale mixture on 3x3
/// blocks (M = 3), distortion channel g / sigma_v^2 from box windows of 2^lev + 1, tolerance
/// 1e-15. Order matters: `ref` is the reference, `dist` the distorted image. Both functions take
/// the 8-bit images (CV_8U, continuous); VIF and IFC of one pair evaluated one after the other
/// on a thread share one analysis.
#include <string>

#include <opencv2/core.hpp>

namespace inklearn::iqa {

/// Smallest image side the 4-level analysis accepts (every subband keeps >= 1 valid block).
int information_fidelity_min_side();

/// VIF = sum of distorted-image information / sum of reference information (sigma_n^2 = 0.4).
/// NaN when the reference carries no information (a flat image).
double vif(const cv::Mat& ref, const cv::Mat& dist);

/// IFC = sum over subbands, blocks and eigenvalues of log2(1 + g^2 s^2 lambda / (sigma_v^2 +
/// 1e-10)), divided by the number of pixels (H * W).
double ifc(const cv::Mat& ref, const cv::Mat& dist);

}  // namespace inklearn::iqa
