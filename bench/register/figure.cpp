// register_figure: one character's registration as pictures (see README.md): the image with the
// prior before (placed by EmTransform, red) and after registration (registered outlines blue,
// medians green, start dot), and the ink coloured by stroke label (unexplained ink black).
#include <cstdio>
#include <string>

#include <CLI/CLI.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "inklearn/core/errors.hpp"
#include "inklearn/glyph/glyph.hpp"
#include "inklearn/glyph/package.hpp"
#include "inklearn/registration/registration.hpp"
#include "inklearn/registration/synth.hpp"

namespace reg = inklearn::registration;

namespace {

std::vector<cv::Point> to_cv(const Eigen::MatrixXd& p) {
  std::vector<cv::Point> out;
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    out.emplace_back(static_cast<int>(p(i, 0) * 16), static_cast<int>(p(i, 1) * 16));
  }
  return out;
}

void draw_prior(cv::Mat& canvas, const std::vector<inklearn::glyph::Outline>& outlines,
                const std::vector<Eigen::MatrixXd>& medians, const cv::Scalar& outline_colour,
                const cv::Scalar& median_colour) {
  for (const auto& o : outlines) {
    for (const auto& c : o.contours) {
      cv::polylines(canvas, std::vector{to_cv(c)}, true, outline_colour, 1, cv::LINE_AA, 2);
    }
  }
  for (const auto& m : medians) {
    cv::polylines(canvas, std::vector{to_cv(m)}, false, median_colour, 2, cv::LINE_AA, 2);
    cv::circle(canvas, to_cv(m).front(), 24, median_colour, -1, cv::LINE_AA, 2);
  }
}

cv::Mat label_picture(const reg::Result& r) {
  cv::Mat out(r.height, r.width, CV_8UC3, cv::Scalar::all(255));
  for (int i = 0; i < r.width * r.height; ++i) {
    const int l = r.labels[static_cast<std::size_t>(i)];
    if (l == reg::kPaper) continue;
    cv::Vec3b colour(0, 0, 0);
    if (l >= 0) {
      cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar((l * 47) % 180, 220, 220)), bgr;
      cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
      colour = bgr.at<cv::Vec3b>(0, 0);
    }
    out.at<cv::Vec3b>(i / r.width, i % r.width) = colour;
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Draw one character's registration (prior before/after, stroke labels)"};
  std::string json, out = "register.png", source = "deformed";
  double strength = 1.0;
  std::uint64_t seed = 1;
  app.add_option("--glyph", json, "hanzi-writer-data document")->required();
  app.add_option("--source", source, "deformed (another hand) or font (LXGW WenKai)");
  app.add_option("--strength", strength);
  app.add_option("--seed", seed);
  app.add_option("--out", out, "PNG to write");
  std::string code;
  app.add_option("--code", code, "hex code point of the character (for --source font)");
  CLI11_PARSE(app, argc, argv);
  try {
    const auto glyph = inklearn::glyph::load_glyph(json);
    reg::DeformOptions d;
    d.strength = strength;
    const inklearn::GrayImage image =
        source == "font"
            ? reg::render_font(inklearn::glyph::utf8_of(std::stol(code, nullptr, 16)), reg::lxgw_wenkai_font(), seed)
            : reg::another_hand(glyph, seed, d).image;
    const reg::Result r = reg::register_prior(glyph, image, {});
    const cv::Mat gray(image.height, image.width, CV_8U, const_cast<std::uint8_t*>(image.pixels.data()));
    cv::Mat left, right;
    cv::cvtColor(gray, left, cv::COLOR_GRAY2BGR);
    cv::resize(left, left, {}, 4, 4, cv::INTER_NEAREST);
    right = left.clone();
    const auto placed = inklearn::glyph::to_pixels(glyph, image.width, image.height);
    draw_prior(left, placed.outlines, placed.medians, {0, 0, 255}, {0, 0, 200});
    draw_prior(right, r.outlines, r.medians, {255, 0, 0}, {0, 160, 0});
    cv::Mat labels;
    cv::resize(label_picture(r), labels, {}, 4, 4, cv::INTER_NEAREST);
    cv::Mat row;
    cv::hconcat(std::vector{left, right, labels}, row);
    cv::imwrite(out, row);
    std::printf("{\"confidence\": %.4f, \"ink_explained\": %.4f, \"median_on_ink\": %.4f}\n", r.confidence.score,
                r.confidence.ink_explained, r.confidence.median_on_ink);
  } catch (const inklearn::Error& e) {
    std::fprintf(stderr, "register_figure: %s\n", e.what());
    return 1;
  }
  return 0;
}
