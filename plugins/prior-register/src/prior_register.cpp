/// \file prior_register.cpp
/// Plugin "prior-register" (stroke-extractor kind): learns from an image written by someone else.
/// The character's prior (its hanzi-writer-data document: an outline and a median per stroke, in
/// writing order) is registered to the image — moments, affine then non-rigid coherent point
/// drift, a per-stroke shift (libs/registration) — and every ink pixel is labelled with its
/// stroke. Each stroke's samples are its labelled pixels; its prior trajectory is the registered
/// median, so the prior supplies the order and direction the image lacks. A registration whose
/// confidence (medians on ink, outlines on ink) is below min_confidence is refused: the image of
/// one character with the prior of another is not learnt.
#include <cstdio>
#include <iterator>
#include <string>

#include "inklearn/core/errors.hpp"
#include "inklearn/core/kinds/stroke_extractor.hpp"
#include "inklearn/core/plugin.hpp"
#include "inklearn/glyph/glyph.hpp"
#include "inklearn/registration/registration.hpp"

namespace inklearn::prior_register {
namespace {

constexpr ParamSpec kParams[] = {
    {"threshold", ParamType::kInteger, "128", 1, 255, nullptr, false, "Ink is gray < threshold."},
    {"min_confidence", ParamType::kNumber, "0.72", 0, 1, nullptr, false,
     "Refuse the image when the registration's confidence (the share of registered median points on ink, or the "
     "mean of the ink inside registered outlines and the outlines' area on ink when lower) is below this: the "
     "prior does not describe the image (libs/registration/README.md)."},
    {"nonrigid", ParamType::kBoolean, "true", 0, 0, nullptr, false,
     "After the affine alignment, a smooth non-rigid warp (CPD on control points); false: affine only."},
    {"control_points", ParamType::kInteger, "48", 4, 400, nullptr, false,
     "Control points of the non-rigid displacement field (more follow finer deformations, cost grows)."},
    {"stroke_iterations", ParamType::kInteger, "0", 0, 100, nullptr, false,
     "Steps of the per-stroke shift after the global warp (a hand moves strokes independently); 0: none."},
    {"subsample", ParamType::kInteger, "1", 1, 64, nullptr, false,
     "Grid step s of the samples: only pixels with col and row divisible by s are kept (as hanzi-strokes)."},
};

struct Settings {
  registration::Options reg;
  int subsample = 1;
};

class PriorRegister final : public StrokeExtractor {
 public:
  explicit PriorRegister(const Settings& s) : s_(s) {}

 protected:
  StrokeSet do_extract(const StrokeInput& input, const RunContext& ctx) override {
    const std::string& src = input.source;
    if (input.stroke_data.is_null())
      throw DataError(src +
                      ": prior-register needs the character's prior (a hanzi-writer-data document: "
                      "data.stroke_data, or hanzi_dir + character); without one use the \"skeleton\" extractor");
    const glyph::Glyph prior = glyph::parse_glyph(input.stroke_data, src + " stroke data");
    const registration::Result r = registration::register_prior(prior, input.image, s_.reg);
    registration::require_accepted(r, s_.reg);
    StrokeSet out{input.image.width, input.image.height, {}};
    std::vector<std::vector<std::pair<int, int>>> pixels(r.medians.size());
    for (int row = 0; row < r.height; ++row)
      for (int col = 0; col < r.width; ++col) {
        const int k =
            r.labels[static_cast<std::size_t>(row) * static_cast<std::size_t>(r.width) + static_cast<std::size_t>(col)];
        if (k >= 0 && col % s_.subsample == 0 && row % s_.subsample == 0)
          pixels[static_cast<std::size_t>(k)].emplace_back(col, row);
      }
    for (std::size_t k = 0; k < pixels.size(); ++k) {
      if (pixels[k].empty())
        throw DataError(src + ": stroke " + std::to_string(k + 1) + " of the prior finds no ink in the image" +
                        " after registration: the prior does not describe the image");
      Stroke st;
      st.samples.resize(static_cast<Eigen::Index>(pixels[k].size()), 2);
      for (std::size_t i = 0; i < pixels[k].size(); ++i)
        st.samples.row(static_cast<Eigen::Index>(i)) << pixels[k][i].first, pixels[k][i].second;
      st.median = glyph::to_sample_frame(r.medians[k]);
      out.strokes.push_back(std::move(st));
    }
    out.details = details(r);
    char msg[160];
    std::snprintf(msg, sizeof msg,
                  "registered %zu strokes: %.1f %% of the ink explained, %.1f %% of the medians on ink",
                  r.medians.size(), 100.0 * r.confidence.ink_explained, 100.0 * r.confidence.median_on_ink);
    ctx.report("prior-register", 1.0, msg);
    return out;
  }

 private:
  static nlohmann::json details(const registration::Result& r) {
    return {{"confidence",
             {{"score", r.confidence.score},
              {"ink_explained", r.confidence.ink_explained},
              {"median_on_ink", r.confidence.median_on_ink},
              {"ink_in_outlines", r.confidence.ink_in_outlines},
              {"outlines_on_ink", r.confidence.outlines_on_ink},
              {"weakest_stroke_on_ink", r.confidence.weakest_stroke_on_ink},
              {"global_on_ink", r.confidence.global_on_ink},
              {"displacement_px", r.confidence.displacement_px}}},
            {"iterations", {{"affine", r.affine_iterations}, {"nonrigid", r.nonrigid_iterations}}},
            {"milliseconds",
             {{"points", r.timings.points_ms},
              {"global", r.timings.global_ms},
              {"nonrigid", r.timings.nonrigid_ms},
              {"strokes", r.timings.strokes_ms},
              {"labels", r.timings.labels_ms},
              {"total", r.timings.total_ms}}}};
  }

  Settings s_;
};

Plugin* create(const Params& p) {
  Settings s;
  s.reg.ink_threshold = static_cast<int>(p.integer("threshold"));
  s.reg.min_confidence = p.number("min_confidence");
  s.reg.use_nonrigid = p.boolean("nonrigid");
  s.reg.control_points = static_cast<int>(p.integer("control_points"));
  s.reg.stroke_iterations = static_cast<int>(p.integer("stroke_iterations"));
  s.subsample = static_cast<int>(p.integer("subsample"));
  return new PriorRegister(s);
}

const PluginDescriptor kDescriptor{
    kAbiVersion,
    PluginKind::kStrokeExtractor,
    "prior-register",
    "1.0.0",
    "Strokes of an image written by anyone: the character's prior registered to it (order, direction from the prior)",
    INKLEARN_BUILD_ID,
    kParams,
    std::size(kParams),
    &create,
};

}  // namespace
}  // namespace inklearn::prior_register

INKLEARN_PLUGIN(inklearn::prior_register::kDescriptor)
