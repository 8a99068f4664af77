// `inklearn compare`: every metric plugin on one image pair (see compare.hpp).
#include "inklearn/host/compare.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <limits>
#include <ostream>

#include "inklearn/core/errors.hpp"
#include "inklearn/host/pipeline.hpp"
#include "io/image.hpp"

namespace inklearn::host {
namespace {

constexpr const char* kPaperOrder[] = {"psnr", "fsim", "ssim", "vsi", "vif", "ifc", "voi", "mse", "dists", "lpips"};

std::string value_text(double value, bool available) {
  if (!available || std::isnan(value)) return "n/a";
  if (std::isinf(value)) return value > 0 ? "+inf" : "-inf";
  char text[32];
  std::snprintf(text, sizeof text, "%.10g", value);  // the table; --json has every digit
  return text;
}

std::vector<std::string> chosen_metrics(const CompareOptions& options, const PluginRegistry& registry) {
  const std::vector<std::string> all = metric_plugin_ids(registry);
  if (options.metrics.empty()) {
    if (all.empty())
      throw ConfigError(
          "compare: no metric plugins found (is the plugin folder on the search path? see `inklearn plugins`)");
    return all;
  }
  for (const auto& id : options.metrics)
    if (std::find(all.begin(), all.end(), id) == all.end()) {
      std::string known;
      for (const auto& k : all) known += " " + k;
      throw ConfigError("--metrics: '" + id + "' is not a metric plugin; metric plugins found:" +
                        (known.empty() ? std::string(" none") : known));
    }
  return options.metrics;
}

}  // namespace

std::vector<std::string> metric_plugin_ids(const PluginRegistry& registry) {
  std::vector<std::string> ids;
  for (const auto& p : registry.plugins())
    if (p.descriptor->kind == PluginKind::kMetric) ids.emplace_back(p.descriptor->id);
  const auto rank = [](const std::string& id) {
    const auto* end = std::end(kPaperOrder);
    return static_cast<std::size_t>(std::find(std::begin(kPaperOrder), end, id) - std::begin(kPaperOrder));
  };
  std::sort(ids.begin(), ids.end(),
            [&](const std::string& a, const std::string& b) { return rank(a) != rank(b) ? rank(a) < rank(b) : a < b; });
  return ids;
}

const char* direction_name(MetricDirection direction) {
  return direction == MetricDirection::kHigherIsBetter ? "higher" : "lower";
}

nlohmann::json metric_value_json(double value, bool available) {
  if (!available || std::isnan(value)) return nullptr;
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  return value;
}

double metric_value_from_json(const nlohmann::json& value) {
  if (value.is_number()) return value.get<double>();
  if (value == "inf" || value == "+inf") return std::numeric_limits<double>::infinity();
  if (value == "-inf") return -std::numeric_limits<double>::infinity();
  return std::numeric_limits<double>::quiet_NaN();
}

void compare_images(const CompareOptions& options, const std::vector<std::filesystem::path>& plugin_dirs,
                    std::ostream& out, std::ostream& err) {
  const LoadedImage reference = load_gray_image(options.reference);
  const LoadedImage test = load_gray_image(options.test);
  for (const auto& [image, file] : {std::pair{&reference, &options.reference}, std::pair{&test, &options.test}})
    for (const auto& note : image->notes) err << "inklearn: note: " << file->string() << ": " << note << "\n";
  if (reference.image.width != test.image.width || reference.image.height != test.image.height)
    throw DataError("compare: image sizes differ: " + options.reference.string() + " is " +
                    std::to_string(reference.image.width) + "x" + std::to_string(reference.image.height) + ", " +
                    options.test.string() + " is " + std::to_string(test.image.width) + "x" +
                    std::to_string(test.image.height));

  const auto registry = make_registry(plugin_dirs);
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& id : chosen_metrics(options, *registry)) {
    const auto metric = registry->create_as<Metric>(id, nlohmann::json::object(), "/" + id);
    const MetricValue v = metric->evaluate(reference.image, test.image);
    rows.push_back({{"id", id},
                    {"name", metric->name()},
                    {"version", metric->descriptor()->version},
                    {"value", metric_value_json(v.value, v.available)},
                    {"available", v.available},
                    {"reason", v.reason},
                    {"better", direction_name(metric->direction())},
                    {"ideal", metric_value_json(metric->ideal(), true)}});
    if (!options.json) {
      out << std::left << std::setw(7) << metric->name() << " " << std::setw(14) << value_text(v.value, v.available)
          << " " << std::setw(15) << (std::string(direction_name(metric->direction())) + " is better") << " ideal "
          << value_text(metric->ideal(), true);
      if (!v.available) out << "  unavailable: " << v.reason;
      out << "\n";
    }
  }
  if (options.json)
    out << nlohmann::json{{"format", "inklearn.compare"},
                          {"format_version", 1},
                          {"reference", options.reference.string()},
                          {"test", options.test.string()},
                          {"width", test.image.width},
                          {"height", test.image.height},
                          {"metrics", rows}}
               .dump(2)
        << "\n";
}

}  // namespace inklearn::host
