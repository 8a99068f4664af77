#pragma once
/// \file pixel_metrics.hpp
/// The metrics that look at pixels one by one: MSE, PSNR and the variation of information.
/// Inputs are CV_8U images of equal size (reference first).
#include <opencv2/core.hpp>

namespace inklearn::iqa {

/// mean((R - D)^2) on the 0..255 scale.
double mean_squared_error(const cv::Mat& ref, const cv::Mat& dist);

/// 10 log10(255^2 / MSE) in dB; +inf for identical images.
double psnr(const cv::Mat& ref, const cv::Mat& dist);

/// Variation of information between the two images read as label maps of their 256 gray levels:
/// H(R|D) + H(D|R) in bits, from the joint 256 x 256 histogram (scikit-image's
/// variation_of_information, sum of its two terms).
double variation_of_information(const cv::Mat& ref, const cv::Mat& dist);

}  // namespace inklearn::iqa
