/// \file skeleton_bench.cpp
/// The skeleton stroke extractor against the true medians of the hanzi data (see
/// stroke_metrics.hpp for the matching and the metrics).
///
///   skeleton_bench [--data DIR] [--images DIR] [--every N] [--params JSON] [--match PX]
///                  [--prior] [--align] [--summary FILE.md] [--overlay DIR]
///
/// DIR (default: the installed hanzi-writer-data package) holds the documents (<hex>.json or
/// <char>.json), --images (default: DIR) the <hex>.png images, e.g. renders of render_check --out
/// (a character without one is rendered from its outlines at 256 x 256); only the image is given
/// to the extractor (with --prior also the document, as the prior); --align fits the true medians
/// to the ink by their outlines' bounding box (for images not rendered from the document, e.g.
/// font_images.py's: the truth is then only roughly placed); --every N takes every N-th
/// character (by code point) for a sample of a large set. One JSON line per character, then a
/// summary line; --summary also writes the
/// figures as a Markdown table; --overlay draws each character's extracted medians (numbered in
/// writing order, a dot at the start) over its image, 3x enlarged, as <hex>.png for inspection.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "char_files.hpp"
#include "inklearn/core/errors.hpp"
#include "inklearn/core/kinds/stroke_extractor.hpp"
#include "inklearn/core/loader.hpp"
#include "inklearn/glyph/glyph.hpp"
#include "inklearn/glyph/package.hpp"
#include "inklearn/stroke_measures/stroke_measures.hpp"
#include "stroke_metrics.hpp"

namespace fs = std::filesystem;
namespace g = inklearn::glyph;

namespace {

void write_overlay(const fs::path& file, const cv::Mat& gray, const inklearn::StrokeSet& s) {
  constexpr int kScale = 3;
  cv::Mat big, bgr;
  cv::resize(gray, big, gray.size() * kScale, 0, 0, cv::INTER_NEAREST);
  cv::cvtColor(big * 0.4 + 153, bgr, cv::COLOR_GRAY2BGR);
  const cv::Scalar colours[] = {{0, 0, 255}, {255, 0, 0}, {0, 160, 0}, {200, 0, 200}, {0, 140, 255}, {160, 160, 0}};
  for (std::size_t k = 0; k < s.strokes.size(); ++k) {
    const Eigen::MatrixXd& m = s.strokes[k].median;
    const cv::Scalar c = colours[k % std::size(colours)];
    auto at = [&](Eigen::Index i) { return cv::Point2d((m(i, 0) + 0.5) * kScale, (m(i, 1) + 0.5) * kScale); };
    for (Eigen::Index i = 0; i + 1 < m.rows(); ++i) cv::line(bgr, at(i), at(i + 1), c, 2, cv::LINE_AA);
    cv::circle(bgr, at(0), 6, c, cv::FILLED, cv::LINE_AA);
    cv::putText(bgr, std::to_string(k + 1), at(0) + cv::Point2d(8, -8), cv::FONT_HERSHEY_SIMPLEX, 0.8, c, 2);
  }
  cv::imwrite(file.string(), bgr);
}

struct Options {
  std::string data = inklearn::glyph::package_dir().string(), images, params = "{}", summary, overlay;
  double match = 10.0;
  int every = 1;
  bool prior = false, align = false;
};

// The image of a character: <hex>.png where there is one, else the outlines rendered at 256 x 256.
cv::Mat character_image(const fs::path& png, const inklearn::bench::CharFile& file) {
  cv::Mat m = fs::exists(png) ? cv::imread(png.string(), cv::IMREAD_GRAYSCALE) : cv::Mat();
  if (m.empty()) {
    const inklearn::GrayImage r = g::rasterise(g::to_pixels(g::load_glyph(file.json), 256, 256));
    m = cv::Mat(r.height, r.width, CV_8U, const_cast<std::uint8_t*>(r.pixels.data())).clone();
  }
  return m;
}

// The true medians of a character on its image `m`; with --align fitted to the ink by their
// outlines' bounding box.
std::vector<Eigen::MatrixXd> true_medians(const inklearn::bench::CharFile& file, const cv::Mat& m, bool align) {
  const g::PixelGlyph truth_px = g::to_pixels(g::load_glyph(file.json), m.cols, m.rows);
  std::vector<Eigen::MatrixXd> truth;
  for (const auto& med : truth_px.medians) truth.push_back(g::to_sample_frame(med));
  if (align) {
    Eigen::AlignedBox2d outlines, ink;
    for (const auto& o : truth_px.outlines) outlines.extend(o.bounds);
    outlines.translate(Eigen::Vector2d(-0.5, -0.5));
    for (int y = 0; y < m.rows; ++y)
      for (int x = 0; x < m.cols; ++x)
        if (m.at<std::uint8_t>(y, x) < 128) ink.extend(Eigen::Vector2d(x, y));
    const auto map = inklearn::stroke_measures::BoxMap::fit(outlines, ink);
    for (auto& t : truth) t = map.apply(t);
  }
  return truth;
}

// The comparisons summed over the characters measured, and the errors.
struct Totals {
  int chars = 0, count_ok = 0, errors = 0;
  long true_strokes = 0, pred_strokes = 0, matches = 0, dir_right = 0, order_pairs = 0, order_agree = 0;
  double chamfer_sum = 0, glyph_chamfer_sum = 0, seconds = 0;

  void add(const inklearn::bench::StrokeComparison& c, double dt) {
    ++chars;
    seconds += dt;
    count_ok += c.n_pred == c.n_true;
    true_strokes += c.n_true;
    pred_strokes += c.n_pred;
    matches += c.matches;
    dir_right += c.direction_right;
    order_pairs += c.order_pairs;
    order_agree += c.order_agree;
    chamfer_sum += c.mean_chamfer;
    glyph_chamfer_sum += c.glyph_chamfer;
  }
};

// Extracts the strokes of one character (timed) and compares them with the true medians into
// `line` and the totals.
void measure(inklearn::StrokeExtractor& extractor, const inklearn::bench::CharFile& file, const Options& o,
             Totals& totals, nlohmann::json& line) {
  const fs::path png = fs::path(o.images) / (file.hex + ".png");
  const cv::Mat m = character_image(png, file);
  const inklearn::GrayImage image{m.cols, m.rows, std::vector<std::uint8_t>(m.datastart, m.dataend)};
  const std::vector<Eigen::MatrixXd> truth = true_medians(file, m, o.align);

  const auto t0 = std::chrono::steady_clock::now();
  nlohmann::json doc;  // null: no prior
  if (o.prior) std::ifstream(file.json) >> doc;
  const inklearn::StrokeSet s = extractor.extract({image, doc, png.string()}, inklearn::RunContext{});
  const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!o.overlay.empty()) write_overlay(fs::path(o.overlay) / (file.hex + ".png"), m, s);
  std::vector<Eigen::MatrixXd> pred;
  for (const auto& st : s.strokes) pred.push_back(st.median);
  const auto c = inklearn::bench::compare_strokes(pred, truth, o.match);

  totals.add(c, dt);
  line.update({{"true_strokes", c.n_true},
               {"strokes", c.n_pred},
               {"chamfer", c.mean_chamfer},
               {"glyph_chamfer", c.glyph_chamfer},
               {"matches", c.matches},
               {"direction_right", c.direction_right},
               {"order_pairs", c.order_pairs},
               {"order_agree", c.order_agree},
               {"seconds", dt}});
}

double ratio(double a, double b) { return b > 0 ? a / b : 0.0; }

// The summary line, and with --summary the Markdown table.
void print_summary(const Options& o, const Totals& t) {
  const nlohmann::json total{
      {"task", "skeleton_summary"},
      {"data", o.data},
      {"params", nlohmann::json::parse(o.params)},
      {"prior", o.prior},
      {"align", o.align},
      {"characters", t.chars},
      {"errors", t.errors},
      {"count_accuracy", ratio(t.count_ok, t.chars)},
      {"true_strokes", t.true_strokes},
      {"predicted_strokes", t.pred_strokes},
      {"mean_chamfer_px", ratio(t.chamfer_sum, t.chars)},
      {"mean_glyph_chamfer_px", ratio(t.glyph_chamfer_sum, t.chars)},
      {"match_px", o.match},
      {"matched_recall", ratio(static_cast<double>(t.matches), static_cast<double>(t.true_strokes))},
      {"matched_precision", ratio(static_cast<double>(t.matches), static_cast<double>(t.pred_strokes))},
      {"direction_accuracy", ratio(static_cast<double>(t.dir_right), static_cast<double>(t.matches))},
      {"order_accuracy", ratio(static_cast<double>(t.order_agree), static_cast<double>(t.order_pairs))},
      {"ms_per_character", ratio(1000 * t.seconds, t.chars)}};
  std::printf("%s\n", total.dump().c_str());
  if (!o.summary.empty()) {
    std::ofstream md(o.summary);
    md << "| characters | stroke-count accuracy | mean Chamfer (matched pairs, px) | glyph Chamfer (px) | "
          "recall / precision (match < "
       << o.match << " px) | direction accuracy | order accuracy | ms per character |\n"
       << "|---|---|---|---|---|---|---|---|\n"
       << "| " << t.chars << " | " << ratio(t.count_ok, t.chars) << " | " << ratio(t.chamfer_sum, t.chars) << " | "
       << ratio(t.glyph_chamfer_sum, t.chars) << " | " << ratio(double(t.matches), double(t.true_strokes)) << " / "
       << ratio(double(t.matches), double(t.pred_strokes)) << " | " << ratio(double(t.dir_right), double(t.matches))
       << " | " << ratio(double(t.order_agree), double(t.order_pairs)) << " | " << ratio(1000 * t.seconds, t.chars)
       << " |\n";
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Measure the skeleton stroke extractor against the true medians"};
  Options o;
  app.add_option("--data", o.data, "folder of <hex>.json or <char>.json (default: the installed hanzi-writer-data)");
  app.add_option("--images", o.images, "folder of <hex>.png (default: --data; absent: rendered from the outlines)");
  app.add_option("--every", o.every, "take every N-th character")->check(CLI::Range(1, 1000000));
  app.add_option("--params", o.params, "skeleton parameters as a JSON object");
  app.add_option("--match", o.match, "Chamfer distance (px) below which a pair of strokes is a match");
  app.add_flag("--align", o.align, "fit the true medians to the ink's bounding box (images in another font)");
  app.add_flag("--prior", o.prior, "give the extractor the document as its prior (stroke data)");
  app.add_option("--summary", o.summary, "write a Markdown summary to this file");
  app.add_option("--overlay", o.overlay, "write <hex>.png overlays of the extracted medians into this folder");
  CLI11_PARSE(app, argc, argv);
  if (!o.overlay.empty()) fs::create_directories(o.overlay);
  if (o.images.empty()) o.images = o.data;
  if (!fs::is_directory(o.data)) {
    std::fprintf(stderr, "skeleton_bench: %s is not a folder\n", o.data.c_str());
    return 2;
  }

  inklearn::PluginRegistry registry;
  registry.load_file(fs::path(INKLEARN_PLUGIN_DIR) / "inklearn_plugin_skeleton.so");
  const auto extractor = registry.create_as<inklearn::StrokeExtractor>("skeleton", nlohmann::json::parse(o.params));

  Totals totals;
  const auto files = inklearn::bench::list_characters(o.data);
  for (std::size_t k = 0; k < files.size(); k += static_cast<std::size_t>(o.every)) {
    const auto& file = files[k];
    nlohmann::json line{{"task", "skeleton"}, {"char", file.hex}};
    try {
      measure(*extractor, file, o, totals, line);
    } catch (const inklearn::Error& e) {
      ++totals.errors;
      line["error"] = e.what();
    }
    std::printf("%s\n", line.dump().c_str());
  }
  print_summary(o, totals);
  return totals.errors > 0 ? 1 : 0;
}
