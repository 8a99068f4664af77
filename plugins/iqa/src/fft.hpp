#pragma once
/// \file fft.hpp
/// The discrete Fourier transforms FSIM and VSI need, with numpy's conventions: unscaled forward
/// transform, inverse scaled by 1/N, frequency origin at [0, 0]. Spectra are CV_64FC2.
#include <opencv2/core.hpp>

namespace inklearn::iqa {

/// Full complex spectrum of a real CV_64F image.
cv::Mat forward_dft(const cv::Mat& image);

/// out = ifft2(spectrum .* filter) (complex, CV_64FC2) for a real CV_64F `filter` of the same size.
void inverse_dft_filtered(const cv::Mat& spectrum, const cv::Mat& filter, cv::Mat& out);

/// Real part of ifft2(spectrum) for a real CV_64F `spectrum` (CV_64F result).
cv::Mat inverse_dft_real_part(const cv::Mat& spectrum);

}  // namespace inklearn::iqa
