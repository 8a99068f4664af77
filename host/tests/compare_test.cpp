// `inklearn compare --json` (through run_cli, with the build's plugin folder): on the pairs of
// tests/data/iqa every metric matches expected.json within its tolerance and equals what the
// metric plugin itself gives on the same images.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "inklearn/core/json_schema.hpp"
#include "inklearn/core/loader.hpp"
#include "inklearn/host/commands.hpp"
#include "inklearn/host/compare.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path kIqa = fs::path(INKLEARN_SOURCE_DIR) / "tests/data/iqa";

nlohmann::json compare_json(const std::string& ref, const std::string& test) {
  const std::string plugins = INKLEARN_TEST_PLUGIN_DIR;
  const char* argv[] = {"inklearn", "compare", ref.c_str(), test.c_str(), "--json", "--plugin-path", plugins.c_str()};
  std::ostringstream out, err;
  REQUIRE(inklearn::host::run_cli(7, argv, out, err) == 0);
  return nlohmann::json::parse(out.str());
}

inklearn::GrayImage read_gray(const fs::path& file) {
  const cv::Mat m = cv::imread(file.string(), cv::IMREAD_UNCHANGED);
  REQUIRE(m.type() == CV_8U);
  inklearn::GrayImage im;
  im.width = m.cols;
  im.height = m.rows;
  im.pixels.assign(m.datastart, m.dataend);
  return im;
}

// expected.json's suggested tolerances: relative for VIF and IFC, absolute otherwise.
bool within(const std::string& id, double value, double expected) {
  if (id == "vif") return std::fabs(value - expected) <= 1e-5 * std::fabs(expected);
  if (id == "ifc") return std::fabs(value - expected) <= 1e-3 * std::fabs(expected);
  const double tol = id == "ssim" ? 1e-6 : (id == "fsim" || id == "vsi") ? 1e-5 : 1e-9;
  return std::fabs(value - expected) <= tol;
}

}  // namespace

TEST_CASE("compare: every referenced metric matches expected.json and the plugin itself") {
  const nlohmann::json expected = inklearn::read_json_file((kIqa / "expected.json").string());
  inklearn::PluginRegistry registry;
  registry.add_directory(INKLEARN_TEST_PLUGIN_DIR);
  for (const auto& [pair, entry] : expected["pairs"].items()) {
    const fs::path ref = kIqa / entry["ref"].get<std::string>(), dist = kIqa / entry["dist"].get<std::string>();
    const nlohmann::json out = compare_json(ref.string(), dist.string());
    const inklearn::GrayImage r = read_gray(ref), d = read_gray(dist);
    std::size_t checked = 0;
    for (const auto& m : out["metrics"]) {
      const std::string id = m["id"];
      INFO(pair << " " << id);
      const auto metric = registry.create_as<inklearn::Metric>(id, nlohmann::json::object());
      CHECK(m["better"] == inklearn::host::direction_name(metric->direction()));
      const inklearn::MetricValue direct = metric->evaluate(r, d);
      CHECK(m["available"] == direct.available);
      if (!direct.available) {
        CHECK(m["value"].is_null());
        CHECK(m["reason"] == direct.reason);
        continue;
      }
      CHECK(m["value"].get<double>() == direct.value);
      const nlohmann::json& ref_value = entry["metrics"].value(id, nlohmann::json());
      if (ref_value.is_number()) {
        CHECK(within(id, m["value"].get<double>(), ref_value.get<double>()));
        ++checked;
      }
    }
    CHECK(checked == 8);
  }
}
