#pragma once
/// \file image_ops.hpp
/// Small image operations shared by the IQA metrics. Every image is a single-channel CV_64F
/// cv::Mat (gray levels 0..255) unless stated otherwise; nothing here allocates per pixel.
#include <opencv2/core.hpp>

#include "inklearn/core/types.hpp"

namespace inklearn::iqa {

/// A read-only CV_8U view of `im` (no copy; valid while `im` lives).
cv::Mat view_u8(const GrayImage& im);

/// `im` as CV_64F gray levels 0..255, written to `out` (reallocated only on a new size).
void to_double(const GrayImage& im, cv::Mat& out);

/// Correlation with a centred kernel of odd size (kernel CV_64F), the image reflected about its
/// edge pixels (MATLAB corrDn 'reflect1' = numpy/torch 'reflect' = OpenCV BORDER_REFLECT_101).
/// Keeps every `step`-th output row and column, starting at 0 (corrDn with start [1 1]), so the
/// result, written to `out` (reallocated only on a new size), is ceil(rows/step) x ceil(cols/step).
void correlate_reflect(const cv::Mat& src, const cv::Mat& kernel, cv::Mat& out, int step = 1);

/// Gradient magnitude sqrt(gx^2 + gy^2) with the 3x3 Scharr kernels divided by 16 and zero
/// padding (piq's gradient_map(scharr_filter)), written to `out` (reallocated only on a new size).
void scharr_magnitude(const cv::Mat& src, cv::Mat& out);

/// Non-overlapping f x f mean pooling without padding (torch avg_pool2d(f)): floor(rows/f) x
/// floor(cols/f). Returns `src` itself for f == 1.
cv::Mat average_pool(const cv::Mat& src, int f);

/// Python's round() of a non-negative double: halves go to the even neighbour.
int round_half_even(double x);

}  // namespace inklearn::iqa
