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

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Render hanzi-writer-data documents and compare them with reference PNGs"};
  std::string data = inklearn::glyph::package_dir().string(), ref, out, summary;
  int size = 256, subsamples = 16;
  double min_iou = 0.99;
  app.add_option("--data", data, "folder of character documents (<hex>.json or <char>.json)");
  app.add_option("--ref", ref, "folder of reference <hex>.png (default: --data)");
  app.add_option("--size", size, "image size S (S x S)")->check(CLI::Range(1, 8192));
  app.add_option("--subsamples", subsamples, "scanlines per pixel row (anti-aliasing)")->check(CLI::Range(1, 256));
  app.add_option("--out", out, "write each render as <hex>.png into this folder");
  app.add_option("--summary", summary, "write a Markdown summary to this file");
  app.add_option("--min-iou", min_iou, "fail when a compared character's ink IoU is below this");
  CLI11_PARSE(app, argc, argv);
  if (!fs::is_directory(data)) {
    std::fprintf(stderr, "render_check: %s is not a folder (run scripts/setup-hanzi.sh for the full set)\n",
                 data.c_str());
    return 2;
  }
  if (ref.empty()) ref = data;
  if (!out.empty()) fs::create_directories(out);

  std::vector<double> ious;
  std::vector<std::string> worst;
  int failed = 0, errors = 0, rendered = 0;
  double total_s = 0;
  for (const auto& file : inklearn::bench::list_characters(data)) {
    nlohmann::json line{{"task", "render"}, {"char", file.hex}};
    try {
      const auto t0 = std::chrono::steady_clock::now();
      const g::Glyph glyph = g::load_glyph(file.json);
      const inklearn::GrayImage img =
          g::rasterise(g::to_pixels(glyph, size, size), {subsamples, g::FillRule::kNonZero});
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      total_s += s;
      ++rendered;
      line["strokes"] = glyph.strokes.size();
      line["seconds"] = s;
      if (!out.empty()) {
        const cv::Mat m(img.height, img.width, CV_8UC1, const_cast<std::uint8_t*>(img.pixels.data()));
        cv::imwrite((fs::path(out) / (file.hex + ".png")).string(), m);
      }
      const fs::path png = fs::path(ref) / (file.hex + ".png");
      if (fs::exists(png)) {
        const cv::Mat m = cv::imread(png.string(), cv::IMREAD_UNCHANGED);
        if (m.type() != CV_8UC1 || m.cols != size || m.rows != size)
          throw inklearn::DataError(png.string() + ": not an 8-bit grayscale " + std::to_string(size) + "x" +
                                    std::to_string(size) + " image");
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
        ious.push_back(iou);
        if (iou < min_iou) {
          ++failed;
          worst.push_back(file.hex);
        }
      }
    } catch (const inklearn::Error& e) {
      ++errors;
      line["error"] = e.what();
    }
    std::printf("%s\n", line.dump().c_str());
  }
  const double iou_min = ious.empty() ? 0 : *std::min_element(ious.begin(), ious.end());
  const nlohmann::json total{{"task", "render_summary"},
                             {"data", data},
                             {"size", size},
                             {"subsamples", subsamples},
                             {"rendered", rendered},
                             {"errors", errors},
                             {"compared", ious.size()},
                             {"iou_min", iou_min},
                             {"iou_median", median_of(ious)},
                             {"below_min_iou", failed},
                             {"min_iou", min_iou},
                             {"render_seconds_total", total_s},
                             {"render_ms_mean", rendered ? 1000 * total_s / rendered : 0.0}};
  std::printf("%s\n", total.dump().c_str());
  if (!summary.empty()) {
    std::ofstream md(summary);
    md << "| data | rendered | parse errors | compared | IoU min | IoU median | below " << min_iou
       << " | ms per character |\n|---|---|---|---|---|---|---|---|\n"
       << "| `" << data << "` | " << rendered << " | " << errors << " | " << ious.size() << " | " << iou_min << " | "
       << median_of(ious) << " | " << failed << " | " << (rendered ? 1000 * total_s / rendered : 0.0) << " |\n";
    for (const auto& w : worst) md << "\nbelow the bound: " << w;
  }
  return failed > 0 || errors > 0 ? 1 : 0;
}
