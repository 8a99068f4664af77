// Plugin library "iqa": the eight full-reference image-quality metrics with reference values
// (docs/metrics.md): PSNR, MSE, SSIM, FSIM, VSI, VIF, IFC and VOI. One Metric class serves all of
// them; each plugin binds it to its function, direction and ideal value.
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <utility>

#include "fsim.hpp"
#include "image_ops.hpp"
#include "information_fidelity.hpp"
#include "inklearn/core/kinds/metric.hpp"
#include "pixel_metrics.hpp"
#include "ssim.hpp"
#include "vsi.hpp"

namespace inklearn::iqa {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr const char* kVersion = "1.0.0";

/// A metric defined by a function of the two images. A NaN result (the metric is undefined for
/// this input) is reported as unavailable with `undefined_reason`, never as a number.
class ImageMetric final : public Metric {
 public:
  using Compute = std::function<double(const GrayImage& reference, const GrayImage& test)>;
  ImageMetric(std::string name, MetricDirection direction, double ideal, Compute compute, std::string undefined_reason)
      : name_(std::move(name)),
        direction_(direction),
        ideal_(ideal),
        compute_(std::move(compute)),
        undefined_reason_(std::move(undefined_reason)) {}

  std::string name() const override { return name_; }
  MetricDirection direction() const override { return direction_; }
  double ideal() const override { return ideal_; }

 protected:
  MetricValue do_evaluate(const GrayImage& reference, const GrayImage& test) const override {
    const double value = compute_(reference, test);
    if (std::isnan(value)) return {value, false, undefined_reason_};
    return {value, true, ""};
  }

 private:
  std::string name_;
  MetricDirection direction_;
  double ideal_;
  Compute compute_;
  std::string undefined_reason_;
};

/// Adapts a function of two CV_64F images (conversion buffers reused by the calling thread).
template <class F>
ImageMetric::Compute on_doubles(F f) {
  return [f](const GrayImage& r, const GrayImage& t) {
    thread_local cv::Mat ref, test;
    to_double(r, ref);
    to_double(t, test);
    return f(ref, test);
  };
}

/// Adapts a function of two CV_8U views.
template <class F>
ImageMetric::Compute on_bytes(F f) {
  return [f](const GrayImage& r, const GrayImage& t) { return f(view_u8(r), view_u8(t)); };
}

Plugin* create_psnr(const Params&) {
  return new ImageMetric("PSNR", MetricDirection::kHigherIsBetter, kInf, on_bytes(psnr), "");
}
Plugin* create_mse(const Params&) {
  return new ImageMetric("MSE", MetricDirection::kLowerIsBetter, 0.0, on_bytes(mean_squared_error), "");
}
Plugin* create_voi(const Params&) {
  return new ImageMetric("VOI", MetricDirection::kLowerIsBetter, 0.0, on_bytes(variation_of_information), "");
}
Plugin* create_ssim(const Params&) {
  return new ImageMetric("SSIM", MetricDirection::kHigherIsBetter, 1.0, on_doubles(ssim), "");
}
Plugin* create_fsim(const Params&) {
  return new ImageMetric("FSIM", MetricDirection::kHigherIsBetter, 1.0, on_doubles(fsim),
                         "FSIM is undefined: neither image has any phase-congruent structure");
}
Plugin* create_vsi(const Params&) {
  return new ImageMetric("VSI", MetricDirection::kHigherIsBetter, 1.0, on_doubles(vsi), "");
}
Plugin* create_vif(const Params&) {
  return new ImageMetric("VIF", MetricDirection::kHigherIsBetter, 1.0, on_bytes(vif),
                         "VIF is undefined: the reference image carries no information (it is flat)");
}
Plugin* create_ifc(const Params&) {
  return new ImageMetric("IFC", MetricDirection::kHigherIsBetter, kInf, on_bytes(ifc),
                         "IFC is undefined: the reference image carries no information (it is flat)");
}

constexpr PluginDescriptor describe(const char* id, const char* summary, Plugin* (*create)(const Params&)) {
  return {kAbiVersion, PluginKind::kMetric, id, kVersion, summary, INKLEARN_BUILD_ID, nullptr, 0, create};
}

const PluginDescriptor kPsnr =
    describe("psnr", "PSNR in dB, peak 255 (higher is better; +inf if identical)", &create_psnr);
const PluginDescriptor kMse = describe("mse", "mean squared error on the 0..255 scale (lower is better)", &create_mse);
const PluginDescriptor kSsim =
    describe("ssim", "SSIM, Wang et al. 2004, Gaussian window (higher is better)", &create_ssim);
const PluginDescriptor kFsim = describe("fsim", "FSIM (grayscale), Zhang et al. 2011 (higher is better)", &create_fsim);
const PluginDescriptor kVsi =
    describe("vsi", "VSI, visual-saliency index, Zhang et al. 2014 (higher is better)", &create_vsi);
const PluginDescriptor kVif =
    describe("vif", "VIF (vifvec, wavelet domain), Sheikh & Bovik 2006 (higher is better)", &create_vif);
const PluginDescriptor kIfc =
    describe("ifc", "IFC (ifcvec, per pixel), Sheikh et al. 2005 (higher is better)", &create_ifc);
const PluginDescriptor kVoi =
    describe("voi", "variation of information of the gray levels, bits (lower is better)", &create_voi);

}  // namespace
}  // namespace inklearn::iqa

INKLEARN_PLUGINS(&inklearn::iqa::kPsnr, &inklearn::iqa::kMse, &inklearn::iqa::kSsim, &inklearn::iqa::kFsim,
                 &inklearn::iqa::kVsi, &inklearn::iqa::kVif, &inklearn::iqa::kIfc, &inklearn::iqa::kVoi)
