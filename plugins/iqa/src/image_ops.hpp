#pragma once
/// \file image_ops.hpp
/// Small image operations shared by the IQA metrics. Every image is a single-channel CV_64F
/// cv::Mat (gray levels 0..255) unless stated otherwise; nothing here allocates per pixel.
#include <limits>
#include <vector>

#include <opencv2/core.hpp>

#include "inklearn/core/types.hpp"

namespace inklearn::iqa {

/// The machine epsilon the metrics add where piq adds its eps (FSIM, VSI).
inline constexpr double kEps = std::numeric_limits<double>::epsilon();

/// A read-only CV_8U view of `im` (no copy; valid while `im` lives).
cv::Mat view_u8(const GrayImage& im);

/// `im` as CV_64F gray levels 0..255, written to `out` (reallocated only on a new size).
void to_double(const GrayImage& im, cv::Mat& out);

/// A rows x cols CV_64F header on `buffer`, which grows when needed and never shrinks: work
/// planes whose size changes from call to call (pyramid levels) are allocated once per thread
/// instead of being freed and faulted in again. Valid until `buffer` grows.
cv::Mat plane(std::vector<double>& buffer, int rows, int cols);

/// Gradient magnitude sqrt(gx^2 + gy^2) with the 3x3 Scharr kernels divided by 16 and zero
/// padding (piq's gradient_map(scharr_filter)), written to `out` (reallocated only on a new size).
void scharr_magnitude(const cv::Mat& src, cv::Mat& out);

/// Non-overlapping f x f mean pooling without padding (torch avg_pool2d(f)): floor(rows/f) x
/// floor(cols/f). Returns `src` itself for f == 1.
cv::Mat average_pool(const cv::Mat& src, int f);

/// True when `a` is not empty and has the size, type and bytes of `b` (both continuous): the
/// per-thread caches of a reference's analysis (FSIM, VSI, VIF/IFC) key on it.
bool same_pixels(const cv::Mat& a, const cv::Mat& b);

/// Python's round() of a non-negative double: halves go to the even neighbour.
int round_half_even(double x);

}  // namespace inklearn::iqa
