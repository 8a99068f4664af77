#pragma once
/// \file vsi.hpp
/// VSI of Zhang, Shen & Li (2014) as piq's vsi() in float64, the gray image replicated to RGB:
/// SDSP saliency (log-Gabor omega_0 = 0.021, sigma_f = 1.34 on CIELAB (D50) at 256x256, centre
/// prior sigma_d = 145, warm-colour prior sigma_c = 0.001), LMN colour space, Scharr gradient of
/// L, C1 = 1.27, C2 = 386, C3 = 130, alpha = 0.4, beta = 0.02, max-saliency pooling. SDSP's
/// transforms run in float32 (within 1e-8 of the float64 result; docs/metrics.md, Speed).
#include <opencv2/core.hpp>

namespace inklearn::iqa {

/// SDSP visual saliency map (0..1) of a gray CV_64F image (0..255) replicated to RGB.
void sdsp_saliency(const cv::Mat& gray, cv::Mat& vs);

/// VSI of two CV_64F gray images (0..255) of equal size; symmetric in its arguments (each
/// image's saliency, LMN planes and gradient come from that image alone). Thread-safe. The
/// reference's side is kept per thread and reused while the next call has the same reference.
double vsi(const cv::Mat& ref, const cv::Mat& dist);

}  // namespace inklearn::iqa
