/// \file render_check.cpp
/// Renders character documents with core's glyph renderer and compares them with reference PNGs.
///
///   render_check [--data DIR] [--ref DIR] [--size S] [--subsamples N] [--out DIR]
///                [--summary FILE.md] [--min-iou X]
///
/// DIR holds the documents (default: the hanzi-writer-data package installed by
/// scripts/setup-hanzi.sh; any folder of <hex>.json or <char>.json works). Where --ref (default: DIR) has <hex>.png, the render is
/// compared with it: ink IoU (gray < 128) and mean/max absolute gray difference. One JSON line per
/// character, then one summary line; exit status 1 when a compared character is below --min-iou or
/// a document fails to parse.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "char_files.hpp"
#include "inklearn/core/errors.hpp"
#include "inklearn/glyph/glyph.hpp"
#include "inklearn/glyph/package.hpp"

namespace fs = std::filesystem;
namespace g = inklearn::glyph;

namespace {

double median_of(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Options {
  std::string data = inklearn::glyph::package_dir().string(), ref, out, summary;
  int size = 256, subsamples = 16;
  double min_iou = 0.99;
};

// What the check gathers over the characters.
struct Tally {
  std::vector<double> ious;
  std::vector<std::string> worst;  ///< the characters below --min-iou
  int failed = 0, errors = 0, rendered = 0;
  double total_s = 0;
};

// Compares the render `img` of character `hex` with the reference image `png` into `line` and the tally.
void compare_with_reference(const inklearn::GrayImage& img, const fs::path& png, const std::string& hex,
                            const Options& o, Tally& t, nlohmann::json& line) {
  const cv::Mat m = cv::imread(png.string(), cv::IMREAD_UNCHANGED);
  if (m.type() != CV_8UC1 || m.cols != o.size || m.rows != o.size)
    throw inklearn::DataError(png.string() + ": not an 8-bit grayscale " + std::to_string(o.size) + "x" +
                              std::to_string(o.size) + " image");
  const inklearn::GrayImage refimg{m.cols, m.rows, std::vector<std::uint8_t>(m.datastart, m.dataend)};
  const double iou = g::ink_iou(img, refimg);
  double sum = 0;
  int max_diff = 0;
  for (std::size_t i = 0; i < img.pixels.size(); ++i) {
    const int d = std::abs(int(img.pixels[i]) - int(refimg.pixels[i]));
    sum += d;
    max_diff = std::max(max_diff, d);
  }
  line["iou"] = iou;
  line["mean_abs_diff"] = sum / static_cast<double>(img.pixels.size());
  line["max_abs_diff"] = max_diff;
  t.ious.push_back(iou);
  if (iou < o.min_iou) {
    ++t.failed;
    t.worst.push_back(hex);
  }
}

// Renders one character document (timed), writes the render with --out and compares it with its
// reference image where there is one.
void render_character(const inklearn::bench::CharFile& file, const Options& o, Tally& t, nlohmann::json& line) {
  const auto t0 = std::chrono::steady_clock::now();
  const g::Glyph glyph = g::load_glyph(file.json);
  const inklearn::GrayImage img =
      g::rasterise(g::to_pixels(glyph, o.size, o.size), {o.subsamples, g::FillRule::kNonZero});
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  t.total_s += s;
  ++t.rendered;
  line["strokes"] = glyph.strokes.size();
  line["seconds"] = s;
  if (!o.out.empty()) {
    const cv::Mat m(img.height, img.width, CV_8UC1, const_cast<std::uint8_t*>(img.pixels.data()));
    cv::imwrite((fs::path(o.out) / (file.hex + ".png")).string(), m);
  }
  const fs::path png = fs::path(o.ref) / (file.hex + ".png");
  if (fs::exists(png)) compare_with_reference(img, png, file.hex, o, t, line);
}

// The summary line, and with --summary the Markdown table.
void print_summary(const Options& o, const Tally& t) {
  const double iou_min = t.ious.empty() ? 0 : *std::min_element(t.ious.begin(), t.ious.end());
  const nlohmann::json total{{"task", "render_summary"},
                             {"data", o.data},
                             {"size", o.size},
                             {"subsamples", o.subsamples},
                             {"rendered", t.rendered},
                             {"errors", t.errors},
                             {"compared", t.ious.size()},
                             {"iou_min", iou_min},
                             {"iou_median", median_of(t.ious)},
                             {"below_min_iou", t.failed},
                             {"min_iou", o.min_iou},
                             {"render_seconds_total", t.total_s},
                             {"render_ms_mean", t.rendered ? 1000 * t.total_s / t.rendered : 0.0}};
  std::printf("%s\n", total.dump().c_str());
  if (!o.summary.empty()) {
    std::ofstream md(o.summary);
    md << "| data | rendered | parse errors | compared | IoU min | IoU median | below " << o.min_iou
       << " | ms per character |\n|---|---|---|---|---|---|---|---|\n"
       << "| `" << o.data << "` | " << t.rendered << " | " << t.errors << " | " << t.ious.size() << " | " << iou_min
       << " | " << median_of(t.ious) << " | " << t.failed << " | " << (t.rendered ? 1000 * t.total_s / t.rendered : 0.0)
       << " |\n";
    for (const auto& w : t.worst) md << "\nbelow the bound: " << w;
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Render hanzi-writer-data documents and compare them with reference PNGs"};
  Options o;
  app.add_option("--data", o.data, "folder of character documents (<hex>.json or <char>.json)");
  app.add_option("--ref", o.ref, "folder of reference <hex>.png (default: --data)");
  app.add_option("--size", o.size, "image size S (S x S)")->check(CLI::Range(1, 8192));
  app.add_option("--subsamples", o.subsamples, "scanlines per pixel row (anti-aliasing)")->check(CLI::Range(1, 256));
  app.add_option("--out", o.out, "write each render as <hex>.png into this folder");
  app.add_option("--summary", o.summary, "write a Markdown summary to this file");
  app.add_option("--min-iou", o.min_iou, "fail when a compared character's ink IoU is below this");
  CLI11_PARSE(app, argc, argv);
  if (!fs::is_directory(o.data)) {
    std::fprintf(stderr, "render_check: %s is not a folder (run scripts/setup-hanzi.sh for the full set)\n",
                 o.data.c_str());
    return 2;
  }
  if (o.ref.empty()) o.ref = o.data;
  if (!o.out.empty()) fs::create_directories(o.out);

  Tally t;
  for (const auto& file : inklearn::bench::list_characters(o.data)) {
    nlohmann::json line{{"task", "render"}, {"char", file.hex}};
    try {
      render_character(file, o, t, line);
    } catch (const inklearn::Error& e) {
      ++t.errors;
      line["error"] = e.what();
    }
    std::printf("%s\n", line.dump().c_str());
  }
  print_summary(o, t);
  return t.failed > 0 || t.errors > 0 ? 1 : 0;
}
