// Tests of the iqa plugin library, loaded as a real plugin through inklearn::PluginRegistry:
// agreement with the reference values of tests/data/iqa/expected.json, ideal values, direction
// on a blur series and input errors.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "inklearn/core/errors.hpp"
#include "inklearn/core/json_schema.hpp"
#include "inklearn/core/loader.hpp"
#include "inklearn/test/plugins.hpp"

namespace {

using Catch::Matchers::Contains;
using inklearn::GrayImage;
using inklearn::Metric;
using inklearn::MetricDirection;

const std::filesystem::path kData = std::filesystem::path(INKLEARN_SOURCE_DIR) / "tests/data/iqa";
const std::vector<std::string> kIds = {"psnr", "mse", "ssim", "fsim", "vsi", "vif", "ifc", "voi"};

const inklearn::PluginRegistry& registry() {
  static const auto r = inklearn::test::registry_of({"iqa"});
  return *r;
}

std::shared_ptr<Metric> metric(const std::string& id) { return registry().create_as<Metric>(id, nullptr); }

GrayImage from_mat(const cv::Mat& m) {
  REQUIRE(m.type() == CV_8U);
  GrayImage im;
  im.width = m.cols;
  im.height = m.rows;
  im.pixels.assign(m.datastart, m.dataend);
  return im;
}

cv::Mat read_gray(const std::string& name) {
  cv::Mat m = cv::imread((kData / name).string(), cv::IMREAD_GRAYSCALE);
  REQUIRE_FALSE(m.empty());
  return m;
}

/// Tolerances of expected.json's _about: absolute except VIF and IFC (relative).
struct Tolerance {
  double value;
  bool relative;
};
const std::map<std::string, Tolerance> kTolerance = {
    {"psnr", {1e-9, false}}, {"mse", {1e-9, false}}, {"voi", {1e-9, false}}, {"ssim", {1e-6, false}},
    {"fsim", {1e-5, false}}, {"vsi", {1e-5, false}}, {"vif", {1e-5, true}},  {"ifc", {1e-3, true}}};

}  // namespace

TEST_CASE("the iqa library exports the eight metrics with their names and directions") {
  const std::map<std::string, std::pair<std::string, MetricDirection>> expected = {
      {"psnr", {"PSNR", MetricDirection::kHigherIsBetter}}, {"mse", {"MSE", MetricDirection::kLowerIsBetter}},
      {"ssim", {"SSIM", MetricDirection::kHigherIsBetter}}, {"fsim", {"FSIM", MetricDirection::kHigherIsBetter}},
      {"vsi", {"VSI", MetricDirection::kHigherIsBetter}},   {"vif", {"VIF", MetricDirection::kHigherIsBetter}},
      {"ifc", {"IFC", MetricDirection::kHigherIsBetter}},   {"voi", {"VOI", MetricDirection::kLowerIsBetter}}};
  CHECK(registry().plugins().size() == expected.size());
  for (const auto& [id, props] : expected) {
    CAPTURE(id);
    const auto m = metric(id);
    CHECK(m->name() == props.first);
    CHECK(m->direction() == props.second);
    CHECK(m->label() == id + "@1.0.0");
  }
}

TEST_CASE("every metric matches expected.json within its tolerance on every pair") {
  const nlohmann::json expected = inklearn::read_json_file((kData / "expected.json").string());
  for (const auto& [pair, entry] : expected.at("pairs").items()) {
    const GrayImage ref = from_mat(read_gray(entry.at("ref").get<std::string>()));
    const GrayImage dist = from_mat(read_gray(entry.at("dist").get<std::string>()));
    for (const std::string& id : kIds) {
      const double want = entry.at("metrics").at(id).get<double>();
      const inklearn::MetricValue got = metric(id)->evaluate(ref, dist);
      const Tolerance tol = kTolerance.at(id);
      const double error = std::abs(got.value - want) / (tol.relative ? std::abs(want) : 1.0);
      CAPTURE(pair, id, got.value, want, error);
      CHECK(got.available);
      CHECK(error <= tol.value);
    }
  }
}

TEST_CASE("identical images give each metric's ideal value") {
  const GrayImage ref = from_mat(read_gray("ref_water.png"));
  const GrayImage blur = from_mat(read_gray("dist_blur.png"));
  for (const std::string& id : kIds) {
    CAPTURE(id);
    const auto m = metric(id);
    const inklearn::MetricValue v = m->evaluate(ref, ref);
    REQUIRE(v.available);
    if (id == "ifc") {
      // IFC is unbounded (ideal +inf); the release code's 1e-10 guard keeps the identical-image
      // value finite, far above any distorted image's.
      CHECK(m->ideal() == std::numeric_limits<double>::infinity());
      CHECK(std::isfinite(v.value));
      CHECK(v.value > 10.0 * m->evaluate(ref, blur).value);
    } else if (std::isinf(m->ideal())) {
      CHECK(v.value == m->ideal());
    } else {
      CHECK(v.value == Approx(m->ideal()).margin(1e-12));
    }
  }
}

TEST_CASE("each metric gets monotonically worse in its stated direction along a blur series") {
  const cv::Mat ref = read_gray("ref_water.png");
  const GrayImage reference = from_mat(ref);
  // Up to sigma 3: beyond it VSI rises again on this image (docs/metrics.md).
  const std::vector<double> sigmas = {0.5, 1.0, 1.5, 2.0, 2.5, 3.0};
  for (const std::string& id : kIds) {
    CAPTURE(id);
    const auto m = metric(id);
    const double sign = m->direction() == MetricDirection::kHigherIsBetter ? 1.0 : -1.0;
    double previous = sign * m->evaluate(reference, reference).value;
    for (double sigma : sigmas) {
      cv::Mat blurred;
      cv::GaussianBlur(ref, blurred, cv::Size(0, 0), sigma);
      const double value = sign * m->evaluate(reference, from_mat(blurred)).value;
      CAPTURE(sigma, value, previous);
      CHECK(value < previous);
      previous = value;
    }
  }
}

TEST_CASE("mismatched sizes and empty images are DataErrors naming the problem") {
  const GrayImage ref = from_mat(read_gray("ref_water.png"));
  const GrayImage cropped = from_mat(read_gray("ref_water.png")(cv::Rect(0, 0, 255, 256)).clone());
  const GrayImage empty;
  for (const std::string& id : kIds) {
    CAPTURE(id);
    const auto m = metric(id);
    CHECK_THROWS_MATCHES(m->evaluate(ref, cropped), inklearn::DataError,
                         Catch::Matchers::Message("metric: image sizes differ (256x256 vs 255x256)"));
    CHECK_THROWS_MATCHES(m->evaluate(ref, empty), inklearn::DataError,
                         Catch::Matchers::Message("metric: the test image is empty or malformed"));
    CHECK_THROWS_MATCHES(m->evaluate(empty, ref), inklearn::DataError,
                         Catch::Matchers::Message("metric: the reference image is empty or malformed"));
  }
}

TEST_CASE("images too small for the window or the pyramid are DataErrors giving the minimum") {
  const cv::Mat ref = read_gray("ref_water.png");
  const GrayImage tiny = from_mat(ref(cv::Rect(100, 100, 10, 10)).clone());
  CHECK_THROWS_WITH(metric("ssim")->evaluate(tiny, tiny), Contains("SSIM needs images of at least 11x11"));
  const GrayImage small = from_mat(ref(cv::Rect(60, 60, 60, 60)).clone());
  CHECK_THROWS_AS(metric("vif")->evaluate(small, small), inklearn::DataError);
  CHECK_THROWS_WITH(metric("ifc")->evaluate(small, small), Contains("VIF/IFC need images of at least"));
}

TEST_CASE("VIF, IFC and VOI are evaluated with the reference first") {
  const GrayImage ref = from_mat(read_gray("ref_water.png"));
  const GrayImage noise = from_mat(read_gray("dist_noise.png"));
  for (const std::string id : {"vif", "ifc"}) {
    CAPTURE(id);
    const auto m = metric(id);
    CHECK(m->evaluate(ref, noise).value != Approx(m->evaluate(noise, ref).value).epsilon(1e-3));
  }
  // VOI is symmetric by definition: H(R|D) + H(D|R).
  CHECK(metric("voi")->evaluate(ref, noise).value == Approx(metric("voi")->evaluate(noise, ref).value).epsilon(1e-12));
}

TEST_CASE("VIF, IFC, FSIM, VSI and SSIM do not depend on what was evaluated before (the reference analysis kept per thread)") {
  GrayImage ref = from_mat(read_gray("ref_water.png"));
  const GrayImage blur = from_mat(read_gray("dist_blur.png")), noise = from_mat(read_gray("dist_noise.png"));
  for (const std::string id : {"vif", "ifc", "fsim", "vsi", "ssim"}) {
    CAPTURE(id);
    const auto m = metric(id);
    const double first = m->evaluate(ref, blur).value;
    m->evaluate(ref, noise);  // the same reference: its analysis is reused
    CHECK(m->evaluate(ref, blur).value == first);
    // One pixel of the same image changed (same buffer): analysed again, as a fresh analysis is.
    ref.pixels[1000] ^= 0x40;
    const double changed = m->evaluate(ref, blur).value;
    CHECK(changed != first);
    m->evaluate(noise, blur);  // another reference in between
    CHECK(m->evaluate(ref, blur).value == changed);
    ref.pixels[1000] ^= 0x40;
    CHECK(m->evaluate(ref, blur).value == first);
  }
}

TEST_CASE("FSIM and VSI are symmetric to the bit: each image's side comes from that image alone") {
  const GrayImage ref = from_mat(read_gray("ref_water.png"));
  for (const char* name : {"dist_blur.png", "dist_noise.png"}) {
    CAPTURE(name);
    const GrayImage other = from_mat(read_gray(name));
    for (const std::string id : {"fsim", "vsi"}) {
      CAPTURE(id);
      const auto m = metric(id);
      const double forward = m->evaluate(ref, other).value;
      CHECK(forward < 1.0);
      CHECK(m->evaluate(other, ref).value == forward);
    }
  }
}

TEST_CASE("a flat reference makes VIF unavailable with the reason, not a number") {
  const cv::Mat ref = read_gray("ref_water.png");
  const GrayImage flat = from_mat(cv::Mat(256, 256, CV_8U, cv::Scalar(255)));
  const inklearn::MetricValue v = metric("vif")->evaluate(flat, from_mat(ref));
  CHECK_FALSE(v.available);
  CHECK(std::isnan(v.value));
  CHECK_THAT(v.reason, Contains("no information"));
}

TEST_CASE("FSIM and VSI work on sides that are not powers of two (the cv::dft path)") {
  const cv::Mat ref = read_gray("ref_water.png"), blur = read_gray("dist_blur.png");
  for (int side : {250, 200}) {
    const cv::Rect roi((256 - side) / 2, (256 - side) / 2, side, side);
    const GrayImage r = from_mat(ref(roi).clone()), b = from_mat(blur(roi).clone());
    for (const std::string id : {"fsim", "vsi"}) {
      CAPTURE(side, id);
      const auto m = metric(id);
      CHECK(m->evaluate(r, r).value == Approx(1.0).margin(1e-12));
      const double v = m->evaluate(r, b).value;
      CHECK(v > 0.5);
      CHECK(v < 0.95);
    }
  }
}
