#pragma once
/// \file compare.hpp
/// `inklearn compare REFERENCE TEST`: every image-quality metric plugin on one pair of images
/// (docs/metrics.md), and the helpers the study runner shares with it.
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "inklearn/core/loader.hpp"

namespace inklearn::host {

/// Ids of the metric plugins in `registry`: those of the paper's Table II in its row order
/// (psnr fsim ssim vsi vif ifc voi mse dists lpips), then any other metric plugin by id.
std::vector<std::string> metric_plugin_ids(const PluginRegistry& registry);

/// "higher" or "lower".
const char* direction_name(MetricDirection direction);

/// A metric value as JSON: the number when finite, "inf" / "-inf" for infinities (JSON has no
/// infinity), null when unavailable or NaN.
nlohmann::json metric_value_json(double value, bool available);
/// The inverse of metric_value_json ("+inf" is read as +inf too; null -> NaN).
double metric_value_from_json(const nlohmann::json& value);

struct CompareOptions {
  std::filesystem::path reference;   ///< the demonstration (order matters for VIF, IFC, VOI)
  std::filesystem::path test;        ///< the rendering
  std::vector<std::string> metrics;  ///< metric plugin ids; empty = every metric plugin found
  bool json = false;
};

/// Evaluates the metrics on the pair and prints a table (or JSON, docs/metrics.md) to `out`;
/// conversion notes (colour, 16-bit, alpha -> 8-bit gray) go to `err`. Unavailable metrics are
/// listed with their reason, never with a number.
/// \throws DataError (missing or corrupt file, sizes differ), ConfigError (unknown metric id).
void compare_images(const CompareOptions& options, const std::vector<std::filesystem::path>& plugin_dirs,
                    std::ostream& out, std::ostream& err);

}  // namespace inklearn::host
