// The "character" pipeline: from one static image of a character to a learnt writing skill, its
// reproduction and generalisation, and the simulated writing (docs/character-pipeline.md).
#include <algorithm>
#include <chrono>
#include <ctime>
#include <sstream>

#include "inklearn/core/errors.hpp"
#include "inklearn/core/json_schema.hpp"
#include "inklearn/glyph/glyph.hpp"
#include "inklearn/glyph/package.hpp"
#include "inklearn/host/csv.hpp"
#include "inklearn/registration/synth.hpp"
#include "pipelines/character/character.hpp"
#include "pipelines/registry.hpp"

namespace inklearn::host {
namespace character {
namespace {

constexpr const char* kLearningStages[] = {"input",      "extraction", "fit", "time_encoding",
                                           "regression", "deviation",  "dmp", "rendering"};

double wall_now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

// The generalised character (the demonstration's ink scaled by k about the centre) must keep
// some ink on the canvas: otherwise both generalised images are blank, their ink IoU is the
// vacuous 1 and the generalisation measures nothing.
void check_generalisation_on_canvas(const GrayImage& demo, const Eigen::Vector2d& centre, double k) {
  const Eigen::AlignedBox2d ink = ink_box(demo);
  if (ink.isEmpty()) return;  // no ink: the extraction has already said so
  // The ink's box after p' = C + k (p - C), pixel centres at integers; the canvas spans
  // [-1/2, side - 1/2].
  const auto mapped = [k](double p, double c) { return c + k * (p - c); };
  const double x0 = mapped(ink.min().x() - 0.5, centre.x()), x1 = mapped(ink.max().x() + 0.5, centre.x());
  const double y0 = mapped(ink.min().y() - 0.5, centre.y()), y1 = mapped(ink.max().y() + 0.5, centre.y());
  if (x1 > -0.5 && x0 < demo.width - 0.5 && y1 > -0.5 && y0 < demo.height - 0.5) return;
  std::ostringstream msg;
  msg << "/character/generalise/centre: the character scaled by " << k << " about (" << centre.x() << ", " << centre.y()
      << ") lies outside the " << demo.width << " x " << demo.height << " canvas (its ink would span x " << x0 << " .. "
      << x1 << ", y " << y0 << " .. " << y1
      << "), so the generalisation could not be drawn or measured; choose a centre nearer the character";
  throw ConfigError(msg.str());
}

double cpu_now() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Renders trajectory `which` (learnt or generalised) of every stroke. The trajectories are moved
// into the request and back, also when the renderer throws: no copies of their per-step
// covariances.
GrayImage render(const Plugins& plugins, std::vector<StrokeResult>& strokes, Trajectory StrokeResult::*which, int width,
                 int height) {
  auto renderer =
      plugins.registry->create_as<Renderer>(plugins.renderer.id, plugins.renderer.params, "/renderer/params");
  RenderRequest request{{}, width, height};
  request.strokes.reserve(strokes.size());
  for (StrokeResult& s : strokes) request.strokes.push_back(std::move(s.*which));
  struct MoveBack {
    std::vector<StrokeResult>& strokes;
    Trajectory StrokeResult::*which;
    RenderRequest& request;
    ~MoveBack() {
      for (std::size_t i = 0; i < strokes.size(); ++i) strokes[i].*which = std::move(request.strokes[i]);
    }
  } move_back{strokes, which, request};
  GrayImage img = renderer->render(request);
  if (img.width != width || img.height != height ||
      img.pixels.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height))
    throw AlgorithmError(renderer->label() + " returned a " + std::to_string(img.width) + "x" +
                         std::to_string(img.height) + " image for a " + std::to_string(width) + "x" +
                         std::to_string(height) + " canvas");
  return img;
}

StrokeSet extract(const Options& o, const Plugins& plugins, const GrayImage& image, const nlohmann::json& stroke_data,
                  const RunContext& ctx) {
  auto extractor = plugins.registry->create_as<StrokeExtractor>(plugins.extractor.id, plugins.extractor.params,
                                                                "/stroke_extractor/params");
  const std::string source = !o.image.empty() ? o.image.string()
                             : o.font.empty() ? o.stroke_data.string() + " (rendered)"
                                              : o.label + " in " + o.font.filename().string();
  StrokeSet set = extractor->extract(StrokeInput{image, stroke_data, source}, ctx);
  if (set.strokes.empty()) throw DataError(source + ": " + extractor->label() + " found no strokes");
  if (set.strokes.size() > glyph::kMaxStrokes)
    throw DataError(source + ": " + extractor->label() + " found " + std::to_string(set.strokes.size()) +
                    " strokes; a character has at most " + std::to_string(glyph::kMaxStrokes) +
                    " (is the image a character? noise, texture or a page of text give thousands)");
  return set;
}

}  // namespace

StageClock::StageClock(StageTimes& into) : into_(into) { restart(); }

void StageClock::restart() {
  wall_ = wall_now();
  cpu_ = cpu_now();
}

void StageClock::lap(const std::string& stage) {
  const double w = wall_now(), c = cpu_now();
  into_.wall[stage] += w - wall_;
  into_.cpu[stage] += c - cpu_;
  wall_ = w;
  cpu_ = c;
}

CharacterResult learn_character(const Options& o, const Plugins& plugins, const RunContext& ctx) {
  CharacterResult r;
  for (const auto& stage : kLearningStages) r.seconds.wall[stage] = r.seconds.cpu[stage] = 0.0;
  StageClock clock(r.seconds);
  nlohmann::json& stroke_data = r.stroke_data;  // null: none
  if (!o.stroke_data.empty()) stroke_data = read_json_file(o.stroke_data.string());
  if (o.image.empty() && !o.font.empty()) {
    registration::FontOptions font;
    font.image_size = o.render_size;
    // Each character its own placement: the seed mixes font_seed with the code point.
    const auto cp = static_cast<std::uint64_t>(std::max(glyph::single_code_point(o.label), 0L));
    r.demonstration = registration::render_font(o.label, o.font, o.font_seed * 0x9E3779B97F4A7C15ull + cp, font);
    r.notes.push_back("no image file: the demonstration is the character in the font " + o.font.filename().string() +
                      " at " + std::to_string(o.render_size) + " px (font_seed " + std::to_string(o.font_seed) + ")");
  } else if (o.image.empty()) {
    r.demonstration = render_outlines(stroke_data, o.render_size, o.stroke_data.string());
    r.notes.push_back("no image file: the demonstration is rendered from the outlines at " +
                      std::to_string(o.render_size) + " px");
  } else {
    InputImage in = read_image(o.image);
    r.demonstration = std::move(in.image);
    r.notes = std::move(in.notes);
  }
  for (const auto& note : r.notes) ctx.report("character", -1.0, note);
  clock.lap("input");
  const StrokeSet set = extract(o, plugins, r.demonstration, stroke_data, ctx);
  clock.lap("extraction");
  r.extraction = set.details;
  if (!stroke_data.is_null()) {
    const glyph::PixelGlyph prior = glyph::to_pixels(glyph::parse_glyph(stroke_data, o.stroke_data.string()),
                                                     r.demonstration.width, r.demonstration.height);
    for (const auto& m : prior.medians) r.prior_medians.push_back(glyph::to_sample_frame(m));
  }

  const int w = r.demonstration.width, h = r.demonstration.height;
  r.centre = o.centre ? *o.centre : Eigen::Vector2d(0.5 * w - 0.5, 0.5 * h - 0.5);  // sample frame
  check_generalisation_on_canvas(r.demonstration, r.centre, o.scale);
  const int n = static_cast<int>(set.strokes.size());
  for (int i = 0; i < n; ++i) {
    const Stroke& s = set.strokes[static_cast<std::size_t>(i)];
    if (s.samples.rows() < o.min_stroke_samples) {
      r.skipped.push_back(
          {i, s.samples.rows(),
           "fewer than character.min_stroke_samples = " + std::to_string(o.min_stroke_samples) + " ink samples"});
      ctx.report("character", -1.0, "stroke " + std::to_string(i + 1) + " left out: " + r.skipped.back().reason);
      continue;
    }
    ctx.report("character", static_cast<double>(i) / n, "stroke " + std::to_string(i + 1) + "/" + std::to_string(n));
    r.strokes.push_back(learn_stroke(i, s, o, plugins, r.centre, ctx, r.seconds));
  }
  if (r.strokes.empty())
    throw DataError("no stroke has at least character.min_stroke_samples = " + std::to_string(o.min_stroke_samples) +
                    " ink samples (" + std::to_string(n) + " extracted); nothing to learn");

  clock.restart();  // learn_stroke timed the strokes' stages
  r.simulated = render(plugins, r.strokes, &StrokeResult::learnt, w, h);
  r.generalised = render(plugins, r.strokes, &StrokeResult::generalised, w, h);
  clock.lap("rendering");
  for (auto* times : {&r.seconds.wall, &r.seconds.cpu}) {
    double learning = 0.0;
    for (const auto& stage : kLearningStages) learning += (*times)[stage];
    (*times)["learning"] = learning;
  }
  return r;
}

namespace {

class CharacterPipeline final : public Pipeline {
 public:
  std::string name() const override { return "character"; }
  std::vector<SlotSpec> slots() const override {
    return {{"stroke_extractor", PluginKind::kStrokeExtractor},
            {"mixture", PluginKind::kMixtureModel},
            {"regressor", PluginKind::kRegressor},
            {"primitive", PluginKind::kMovementPrimitive},
            {"renderer", PluginKind::kRenderer},
            {"executor", PluginKind::kExecutor, true}};
  }

  void run(const RunRequest& req) const override {
    StageTimes whole;
    StageClock total(whole);
    Plugins plugins = resolve_plugins(req.config, req.slots, req.registry);
    plugins.fits = req.fits;
    const Options options = parse_options(req.config, plugins.regressor.id);
    const RunContext ctx{options.seed, &req.progress};
    const std::size_t reused_before = req.fits ? req.fits->reused() : 0;
    CharacterResult result = learn_character(options, plugins, ctx);
    if (req.fits) result.reused_fits = req.fits->reused() - reused_before;

    StageClock clock(result.seconds);
    if (plugins.executor) {
      execute_character(result, options, plugins, ctx);
      clock.lap("execution");
    }
    const nlohmann::json metrics = evaluate(result, options, plugins);
    clock.lap("metrics");
    if (options.figures) {
      write_figures(result, options, req.out);
      if (result.executed) write_execution_figures(result, options, req.out);
    }
    clock.lap("figures");
    write_outputs(result, options, metrics, plugins, req.out);
    if (result.executed) write_execution(result, plugins, req.out);
    clock.lap("outputs");
    total.lap("total");
    result.seconds.wall["total"] = whole.wall["total"];
    result.seconds.cpu["total"] = whole.cpu["total"];
    write_summary(result, options, plugins, metrics, req.config, req.out);
    req.progress.report("character", 1.0,
                        "ink IoU " + format_number(result.ink_iou) + ", half-size ink IoU " +
                            format_number(result.generalised_ink_iou));
  }
};

}  // namespace
}  // namespace character

std::unique_ptr<Pipeline> make_character_pipeline() { return std::make_unique<character::CharacterPipeline>(); }

}  // namespace inklearn::host
