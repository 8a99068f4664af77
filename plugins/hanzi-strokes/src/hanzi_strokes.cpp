/// \file hanzi_strokes.cpp
/// Plugin "hanzi-strokes": splits a character image into its strokes with the stroke data of the
/// character (a hanzi-writer-data document: one outline and one median per stroke, in writing
/// order). Each ink pixel goes to the stroke whose outline holds it (assign.hpp); the stroke's
/// median, mapped to the image, is its prior trajectory: it gives the writing direction, and the
/// document's order is the stroke order. See README.md for the parameters and the checks that
/// reject stroke data not matching the image.
#include <cstdio>
#include <iterator>
#include <string>

#include "assign.hpp"
#include "inklearn/core/errors.hpp"
#include "inklearn/core/kinds/stroke_extractor.hpp"
#include "inklearn/core/plugin.hpp"
#include "inklearn/glyph/glyph.hpp"
#include "otsu.hpp"

namespace inklearn::hanzi_strokes {
namespace {

constexpr ParamSpec kParams[] = {
    {"threshold", ParamType::kInteger, "\"auto\"", 1, 255, nullptr, true,
     "Ink is gray < threshold; \"auto\" takes Otsu's threshold of the image."},
    {"subsample", ParamType::kInteger, "1", 1, 64, nullptr, false,
     "Grid step s of the samples (method.md §0): only pixels with col and row divisible by s are kept; "
     "a stroke left without any keeps its first pixel."},
    {"min_stroke_pixels", ParamType::kInteger, "1", 1, 1000000, nullptr, false,
     "A stroke with fewer ink pixels than this (before subsampling) is an error: the data does not match "
     "the image."},
    {"rim_tolerance", ParamType::kNumber, "1.5", 0, 100, nullptr, false,
     "Ink pixels outside every outline go to the nearest outline if their centre is within this many "
     "pixels of it, else they are dropped (the anti-aliased rim lies within 1 px)."},
    {"max_dropped_fraction", ParamType::kNumber, "0.05", 0, 1, nullptr, false,
     "Error when more than this fraction of the ink lies beyond rim_tolerance of every outline."},
    {"min_outline_ink", ParamType::kNumber, "0.8", 0, 1, nullptr, false,
     "Error when less than this fraction of the pixels inside the outlines is ink (the image does not "
     "show the character of the data)."},
};

struct Settings {
  int threshold = 0;  // 0: Otsu
  int subsample = 1;
  std::size_t min_stroke_pixels = 1;
  double rim_tolerance = 1.5;
  double max_dropped_fraction = 0.05;
  double min_outline_ink = 0.8;

  bool operator==(const Settings&) const = default;
};

std::string percent(double fraction) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f %%", 100.0 * fraction);
  return buf;
}

class HanziStrokes final : public StrokeExtractor {
 public:
  explicit HanziStrokes(const Settings& s) : s_(s) {}

 protected:
  StrokeSet do_extract(const StrokeInput& input, const RunContext& ctx) override {
    // A study's variants of one character extract the strokes of one image with one document,
    // one run after another: the last extraction is kept per thread and reused for the same
    // settings, image (size and pixels) and document (`source` only names them in errors).
    struct Last {
      Settings settings;
      GrayImage image;
      nlohmann::json stroke_data;
      StrokeSet strokes;
      std::string report;
      bool valid = false;
    };
    thread_local Last last;
    if (last.valid && last.settings == s_ && last.image.width == input.image.width &&
        last.image.height == input.image.height && last.image.pixels == input.image.pixels &&
        last.stroke_data == input.stroke_data) {
      ctx.report("hanzi-strokes", 1.0, last.report);
      return last.strokes;
    }
    last.valid = false;
    std::string report;
    last.strokes = extract(input, report);
    ctx.report("hanzi-strokes", 1.0, report);
    last.settings = s_;
    last.image = input.image;
    last.stroke_data = input.stroke_data;
    last.report = std::move(report);
    last.valid = true;
    return last.strokes;
  }

 private:
  // The extraction itself; `report` gets the progress message.
  StrokeSet extract(const StrokeInput& input, std::string& report) const {
    const GrayImage& image = input.image;
    const std::string& src = input.source;
    if (input.stroke_data.is_null())
      throw DataError(src +
                      ": hanzi-strokes needs the character's stroke data (a hanzi-writer-data document); "
                      "for an image without stroke data use the \"skeleton\" extractor");
    const glyph::PixelGlyph glyph =
        glyph::to_pixels(glyph::parse_glyph(input.stroke_data, src + " stroke data"), image.width, image.height);

    const int threshold = s_.threshold > 0 ? s_.threshold : otsu_threshold(image);
    std::vector<std::uint8_t> ink(image.pixels.size());
    for (std::size_t i = 0; i < ink.size(); ++i) ink[i] = image.pixels[i] < threshold;
    const Assignment a = assign_pixels(glyph, ink, s_.rim_tolerance);
    check(a, input, threshold);

    StrokeSet out{image.width, image.height, {}};
    for (std::size_t k = 0; k < a.strokes.size(); ++k)
      out.strokes.push_back(make_stroke(a.strokes[k], glyph.medians[k]));
    report = std::to_string(a.ink) + " ink pixels (threshold " + std::to_string(threshold) +
             "): " + std::to_string(a.inside) + " inside outlines, " + std::to_string(a.rim) + " rim, " +
             std::to_string(a.dropped) + " dropped";
    return out;
  }

  // Rejects stroke data that does not explain the image.
  void check(const Assignment& a, const StrokeInput& input, int threshold) const {
    const std::string& src = input.source;
    if (a.ink == 0)
      throw DataError(src + ": the image has no ink (no pixel darker than " + std::to_string(threshold) +
                      "): a blank page?");
    const double dropped = static_cast<double>(a.dropped) / static_cast<double>(a.ink);
    if (dropped > s_.max_dropped_fraction)
      throw DataError(src + ": the stroke data does not match the image: " + percent(dropped) +
                      " of the ink lies outside every stroke outline (max_dropped_fraction " +
                      percent(s_.max_dropped_fraction) + ")");
    const double covered =
        a.outline_area > 0 ? static_cast<double>(a.outline_ink) / static_cast<double>(a.outline_area) : 0.0;
    if (covered < s_.min_outline_ink)
      throw DataError(src + ": the stroke data does not match the image: only " + percent(covered) +
                      " of the area inside the stroke outlines is ink (min_outline_ink " + percent(s_.min_outline_ink) +
                      ")");
    for (std::size_t k = 0; k < a.strokes.size(); ++k)
      if (a.strokes[k].size() < s_.min_stroke_pixels)
        throw DataError(src + ": stroke " + std::to_string(k + 1) + " of the stroke data has " +
                        std::to_string(a.strokes[k].size()) + " ink pixels, fewer than min_stroke_pixels " +
                        std::to_string(s_.min_stroke_pixels) + ": the data does not match the image");
  }

  Stroke make_stroke(const PixelList& pixels, const Eigen::MatrixXd& median) const {
    PixelList kept;
    for (const auto& [col, row] : pixels)
      if (col % s_.subsample == 0 && row % s_.subsample == 0) kept.emplace_back(col, row);
    if (kept.empty()) kept.push_back(pixels.front());
    Stroke st;
    st.samples.resize(static_cast<Eigen::Index>(kept.size()), 2);
    for (std::size_t i = 0; i < kept.size(); ++i) {
      st.samples(static_cast<Eigen::Index>(i), 0) = kept[i].first;
      st.samples(static_cast<Eigen::Index>(i), 1) = kept[i].second;
    }
    st.median = glyph::to_sample_frame(median);
    return st;
  }

  Settings s_;
};

Plugin* create(const Params& p) {
  Settings s;
  s.threshold = p.is_auto("threshold") ? 0 : static_cast<int>(p.integer("threshold"));
  s.subsample = static_cast<int>(p.integer("subsample"));
  s.min_stroke_pixels = static_cast<std::size_t>(p.integer("min_stroke_pixels"));
  s.rim_tolerance = p.number("rim_tolerance");
  s.max_dropped_fraction = p.number("max_dropped_fraction");
  s.min_outline_ink = p.number("min_outline_ink");
  return new HanziStrokes(s);
}

const PluginDescriptor kDescriptor{
    kAbiVersion,
    PluginKind::kStrokeExtractor,
    "hanzi-strokes",
    "1.0.0",
    "Strokes from the image and its hanzi-writer-data outlines and medians (order and direction from the data)",
    INKLEARN_BUILD_ID,
    kParams,
    std::size(kParams),
    &create,
};

}  // namespace
}  // namespace inklearn::hanzi_strokes

INKLEARN_PLUGIN(inklearn::hanzi_strokes::kDescriptor)
