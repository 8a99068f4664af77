#pragma once
/// \file fsim.hpp
/// FSIM of Zhang, Zhang, Mou & Zhang (2011), grayscale (not FSIMc), as piq's fsim(chromatic=False)
/// in float64: phase congruency from log-Gabor filters (4 scales, 4 orientations, minimum
/// wavelength 6, multiplier 2, sigma_f 0.55, delta_theta 1.2, k = 2; Kovesi's PC_2 with the
/// noise threshold divided by 1.7), Scharr gradient magnitude, T1 = 0.85, T2 = 160, PC_max
/// pooling, after f x f average pooling with f = max(1, round(min(H, W) / 256)). The filter
/// bank, the transforms and the phase-congruency passes run in float32 (within 2.5e-7 of the
/// float64 result on the test pairs; docs/metrics.md, Speed).
#include <opencv2/core.hpp>

namespace inklearn::iqa {

/// FSIM of two CV_64F images (0..255) of equal size; symmetric in its arguments (each image's
/// phase congruency and gradient come from that image alone). Thread-safe. The reference's
/// side is kept per thread and reused while the next call has the same reference pixels.
/// The filter bank of an image size (with its noise statistics: 16 inverse transforms, ~60 ms
/// at 256 x 256) is built once per process and size and shared by every caller (the last
/// kCachedBanks sizes are kept), so plugin instances created per run do not rebuild it.
double fsim(const cv::Mat& ref, const cv::Mat& dist);

}  // namespace inklearn::iqa
