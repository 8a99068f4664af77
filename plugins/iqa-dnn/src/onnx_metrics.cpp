// Plugin library "iqa-dnn": LPIPS and DISTS evaluated by a user-supplied ONNX model through
// OpenCV's dnn module (docs/metrics.md says how to export one). Without a model, the metric is
// reported unavailable with the reason: a number is never made up.
#include <cmath>
#include <limits>
#include <mutex>
#include <string>
#include <utility>

#include <opencv2/core.hpp>
#include <opencv2/dnn.hpp>

#include "inklearn/core/errors.hpp"
#include "inklearn/core/kinds/metric.hpp"

namespace inklearn::iqa_dnn {
namespace {

constexpr const char* kVersion = "1.0.0";
constexpr const char* kNoModel = "no ONNX model configured; see docs/metrics.md";

/// How the model wants its inputs: value = gray * scale + offset, replicated to 3 channels.
struct InputRange {
  double scale;
  double offset;
};
constexpr InputRange kMinusOneToOne{2.0 / 255.0, -1.0};  // LPIPS: [-1, 1]
constexpr InputRange kZeroToOne{1.0 / 255.0, 0.0};       // DISTS: [0, 1]

/// A distance computed by an ONNX graph with inputs "ref" and "test" (float, 1 x 3 x H x W) and
/// one output holding a single value.
class OnnxDistance final : public Metric {
 public:
  OnnxDistance(std::string name, InputRange range, const std::string& model_path)
      : name_(std::move(name)), range_(range), path_(model_path) {
    if (path_.empty()) return;
    try {
      net_ = cv::dnn::readNetFromONNX(path_);
    } catch (const cv::Exception& e) {
      throw ConfigError("/model: cannot read the ONNX model '" + path_ + "': " + e.what());
    }
    if (net_.empty()) throw ConfigError("/model: the ONNX model '" + path_ + "' holds no network");
    net_.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
    net_.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
  }

  std::string name() const override { return name_; }
  MetricDirection direction() const override { return MetricDirection::kLowerIsBetter; }
  double ideal() const override { return 0.0; }

 protected:
  MetricValue do_evaluate(const GrayImage& reference, const GrayImage& test) const override {
    if (net_.empty()) return {std::numeric_limits<double>::quiet_NaN(), false, kNoModel};
    const cv::Mat ref = blob(reference), tst = blob(test);
    cv::Mat out;
    {
      // cv::dnn::Net::forward is not re-entrant; one evaluation at a time per instance.
      std::lock_guard<std::mutex> lock(mutex_);
      try {
        net_.setInput(ref, "ref");
        net_.setInput(tst, "test");
        out = net_.forward().clone();
      } catch (const cv::Exception& e) {
        throw AlgorithmError("the ONNX model '" + path_ + "' failed on a " + std::to_string(test.width) + "x" +
                             std::to_string(test.height) +
                             " pair (inputs must be named 'ref' and 'test'): " + e.what());
      }
    }
    if (out.total() != 1 || out.depth() != CV_32F)
      throw AlgorithmError("the ONNX model '" + path_ + "' gave " + std::to_string(out.total()) +
                           " output values; a distance model must output one float");
    const double value = out.ptr<float>()[0];
    if (!std::isfinite(value)) throw AlgorithmError("the ONNX model '" + path_ + "' gave a non-finite distance");
    return {value, true, ""};
  }

 private:
  /// 1 x 3 x H x W float blob: the gray image mapped to the model's range, in every channel.
  cv::Mat blob(const GrayImage& im) const {
    const cv::Mat gray(im.height, im.width, CV_8U, const_cast<std::uint8_t*>(im.pixels.data()));
    cv::Mat plane;
    gray.convertTo(plane, CV_32F, range_.scale, range_.offset);
    const int shape[] = {1, 3, im.height, im.width};
    cv::Mat b(4, shape, CV_32F);
    for (int c = 0; c < 3; ++c) plane.copyTo(cv::Mat(im.height, im.width, CV_32F, b.ptr<float>(0, c)));
    return b;
  }

  std::string name_;
  InputRange range_;
  std::string path_;
  mutable cv::dnn::Net net_;
  mutable std::mutex mutex_;
};

const ParamSpec kParams[] = {
    {"model", ParamType::kString, "\"\"", 0, 0, nullptr, false,
     "path of the ONNX model (inputs 'ref' and 'test', 1x3xHxW float; one output value); empty: the "
     "metric reports itself unavailable"},
};

Plugin* create_lpips(const Params& p) { return new OnnxDistance("LPIPS", kMinusOneToOne, p.string("model")); }
Plugin* create_dists(const Params& p) { return new OnnxDistance("DISTS", kZeroToOne, p.string("model")); }

const PluginDescriptor kLpips{kAbiVersion,
                              PluginKind::kMetric,
                              "lpips",
                              kVersion,
                              "LPIPS (Zhang et al. 2018) from a user-supplied ONNX model, inputs in [-1, 1] "
                              "(lower is better)",
                              INKLEARN_BUILD_ID,
                              kParams,
                              1,
                              &create_lpips};
const PluginDescriptor kDists{kAbiVersion,
                              PluginKind::kMetric,
                              "dists",
                              kVersion,
                              "DISTS (Ding et al. 2020) from a user-supplied ONNX model, inputs in [0, 1] "
                              "(lower is better)",
                              INKLEARN_BUILD_ID,
                              kParams,
                              1,
                              &create_dists};

}  // namespace
}  // namespace inklearn::iqa_dnn

INKLEARN_PLUGINS(&inklearn::iqa_dnn::kLpips, &inklearn::iqa_dnn::kDists)
