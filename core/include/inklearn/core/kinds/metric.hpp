#pragma once
/// \file kinds/metric.hpp
/// Slot "metric": a full-reference image-quality metric (PSNR, SSIM, FSIM, ...).
#include <string>

#include "inklearn/core/plugin.hpp"
#include "inklearn/core/types.hpp"

namespace inklearn {

/// Which way is better.
enum class MetricDirection : int { kHigherIsBetter = 1, kLowerIsBetter = -1 };

/// One metric value. `available` is false when the metric could not be computed (e.g. a learnt
/// metric without its model file); then `value` is NaN and `reason` says why. Never a made-up
/// number.
struct MetricValue {
  double value = 0.0;
  bool available = true;
  std::string reason;
};

class INKLEARN_CORE_EXPORT Metric : public Plugin {
 public:
  ~Metric() override;
  PluginKind kind() const final { return PluginKind::kMetric; }
  /// Short upper-case name as in the paper ("PSNR").
  virtual std::string name() const = 0;
  virtual MetricDirection direction() const = 0;
  /// The best value: that of identical images for a bounded metric (1 for SSIM, 0 for MSE); +inf for
  /// an unbounded one (PSNR reaches it for identical images, IFC only approaches it).
  virtual double ideal() const = 0;
  /// reference = demonstration, test = rendering (order matters for VIF, IFC, VOI).
  /// Checks both are non-empty 8-bit images of the same size.
  MetricValue evaluate(const GrayImage& reference, const GrayImage& test) const;

 protected:
  virtual MetricValue do_evaluate(const GrayImage& reference, const GrayImage& test) const = 0;
};

}  // namespace inklearn
