// Tests of the iqa-dnn plugin library (LPIPS, DISTS from ONNX), loaded through the registry, with
// the stand-in model tests/tiny_distance.onnx (mean squared difference of a fixed convolution).
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <memory>
#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "inklearn/core/errors.hpp"
#include "inklearn/core/loader.hpp"
#include "inklearn/test/plugins.hpp"

namespace {

using Catch::Matchers::Contains;
using inklearn::GrayImage;
using inklearn::Metric;

const std::filesystem::path kSource = INKLEARN_SOURCE_DIR;
const std::string kModel = (kSource / "plugins/iqa-dnn/tests/tiny_distance.onnx").string();

const inklearn::PluginRegistry& registry() {
  static const auto r = inklearn::test::registry_of({"iqa-dnn"});
  return *r;
}

std::shared_ptr<Metric> metric(const std::string& id, const std::string& model) {
  return registry().create_as<Metric>(id, {{"model", model}});
}

GrayImage read_gray(const std::string& name) {
  const cv::Mat m = cv::imread((kSource / "tests/data/iqa" / name).string(), cv::IMREAD_GRAYSCALE);
  REQUIRE_FALSE(m.empty());
  GrayImage im;
  im.width = m.cols;
  im.height = m.rows;
  im.pixels.assign(m.datastart, m.dataend);
  return im;
}

}  // namespace

TEST_CASE("LPIPS and DISTS describe themselves as distances") {
  for (const auto& [id, name] : {std::pair{"lpips", "LPIPS"}, std::pair{"dists", "DISTS"}}) {
    const auto m = metric(id, "");
    CHECK(m->name() == name);
    CHECK(m->direction() == inklearn::MetricDirection::kLowerIsBetter);
    CHECK(m->ideal() == 0.0);
  }
}

TEST_CASE("without a model the metric is unavailable with the reason, never a number") {
  const GrayImage ref = read_gray("ref_water.png"), blur = read_gray("dist_blur.png");
  for (const std::string id : {"lpips", "dists"}) {
    CAPTURE(id);
    const inklearn::MetricValue v = registry().create_as<Metric>(id, nullptr)->evaluate(ref, blur);
    CHECK_FALSE(v.available);
    CHECK(std::isnan(v.value));
    CHECK(v.reason == "no ONNX model configured; see docs/metrics.md");
  }
}

TEST_CASE("an ONNX model gives 0 for identical images, is symmetric and deterministic") {
  const GrayImage ref = read_gray("ref_water.png"), blur = read_gray("dist_blur.png");
  for (const std::string id : {"lpips", "dists"}) {
    CAPTURE(id);
    const auto m = metric(id, kModel);
    const inklearn::MetricValue same = m->evaluate(ref, ref);
    REQUIRE(same.available);
    CHECK(same.value == 0.0);
    const double d = m->evaluate(ref, blur).value;
    CHECK(d > 0.0);
    CHECK(m->evaluate(blur, ref).value == d);
    CHECK(metric(id, kModel)->evaluate(ref, blur).value == d);
  }
}

TEST_CASE("the inputs are scaled to [-1, 1] for LPIPS and to [0, 1] for DISTS") {
  // The stand-in model is a squared difference of a linear map, so twice the input range gives
  // four times the distance.
  const GrayImage ref = read_gray("ref_water.png"), noise = read_gray("dist_noise.png");
  const double lpips = metric("lpips", kModel)->evaluate(ref, noise).value;
  const double dists = metric("dists", kModel)->evaluate(ref, noise).value;
  CHECK(lpips == Approx(4.0 * dists).epsilon(1e-4));
}

TEST_CASE("the model distance grows along a blur series") {
  const cv::Mat ref = cv::imread((kSource / "tests/data/iqa/ref_water.png").string(), cv::IMREAD_GRAYSCALE);
  const auto m = metric("dists", kModel);
  const GrayImage reference = read_gray("ref_water.png");
  double previous = 0.0;
  for (double sigma : {0.5, 1.0, 2.0, 3.0}) {
    cv::Mat blurred;
    cv::GaussianBlur(ref, blurred, cv::Size(0, 0), sigma);
    GrayImage b;
    b.width = blurred.cols;
    b.height = blurred.rows;
    b.pixels.assign(blurred.datastart, blurred.dataend);
    const double d = m->evaluate(reference, b).value;
    CAPTURE(sigma, d, previous);
    CHECK(d > previous);
    previous = d;
  }
}

TEST_CASE("an unreadable model file is refused when the metric is created, naming the file") {
  CHECK_THROWS_WITH(metric("lpips", "/nonexistent/lpips.onnx"),
                    Contains("cannot read the ONNX model '/nonexistent/lpips.onnx'"));
}
