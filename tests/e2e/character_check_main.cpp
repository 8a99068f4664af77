// Helper of the character e2e cases (character_driver.cmake), independent of the pipeline's code:
//   inklearn_character_check fixtures DIR SOURCE_PNG
//       writes the bad and unusual inputs: blank.png, one_pixel.png, ink_1x1.png, corrupt.png,
//       colour.png, alpha.png and gray16.png (the last three are SOURCE_PNG in other pixel formats)
//   inklearn_character_check check RESULTS --min-iou A --min-half-iou B --max-end-error C
//       recomputes from the files of a results folder: the ink IoU (gray < 128) of simulated.png
//       with demonstration.png; the half-size demonstration (demonstration.png shrunk by 2 with
//       area averaging and centred on the canvas: the default generalisation, scale 0.5 about the
//       image centre) and its ink IoU with generalised.png; for every stroke, the distance of the
//       DMP reproduction's last point from the learnt trajectory's last point, relative to the
//       learnt trajectory's length. Prints them; exits 1 when a bound is missed.
//   inklearn_character_check truth DOC SIZE DIR
//       writes the ground truth of DOC (a hanzi-writer-data document) rendered at SIZE x SIZE, in
//       the format of data.ground_truth (docs/configs.md): labels.png (16-bit, 0 = paper, k + 1 =
//       stroke k at pixel centres inside stroke k's outline, the later stroke where two overlap),
//       medians.json (the medians in image pixels) and reversed1.json (the same with the first
//       median reversed: a stroke written backwards).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "inklearn/glyph/glyph.hpp"
#include "inklearn/host/csv.hpp"

namespace fs = std::filesystem;

namespace {

cv::Mat read_gray(const fs::path& file) {
  cv::Mat m = cv::imread(file.string(), cv::IMREAD_UNCHANGED);
  if (m.empty() || m.type() != CV_8UC1) throw std::runtime_error(file.string() + ": not an 8-bit gray PNG");
  return m;
}

double ink_iou(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size()) throw std::runtime_error("image sizes differ");
  const cv::Mat ia = a < 128, ib = b < 128;
  const double inter = cv::countNonZero(ia & ib), uni = cv::countNonZero(ia | ib);
  return uni > 0 ? inter / uni : 1.0;
}

void write(const fs::path& file, const cv::Mat& m) {
  if (!cv::imwrite(file.string(), m)) throw std::runtime_error("cannot write " + file.string());
}

void fixtures(const fs::path& dir, const fs::path& source) {
  fs::create_directories(dir);
  const cv::Mat gray = read_gray(source);
  write(dir / "blank.png", cv::Mat(256, 256, CV_8UC1, cv::Scalar(255)));
  cv::Mat one(256, 256, CV_8UC1, cv::Scalar(255));
  one.at<std::uint8_t>(128, 128) = 0;
  write(dir / "one_pixel.png", one);
  write(dir / "ink_1x1.png", cv::Mat(1, 1, CV_8UC1, cv::Scalar(0)));
  {
    std::ofstream out(dir / "corrupt.png", std::ios::binary);
    out << "\x89PNG\r\n\x1a\n" << std::string(64, '\x07');
  }
  cv::Mat colour;  // dark blue ink on white
  cv::cvtColor(gray, colour, cv::COLOR_GRAY2BGR);
  colour.forEach<cv::Vec3b>(
      [](cv::Vec3b& p, const int*) { p[1] = p[2] = static_cast<std::uint8_t>(std::min(255, p[0] + 40)); });
  write(dir / "colour.png", colour);
  cv::Mat alpha(gray.size(), CV_8UC4);  // black ink whose opacity is the ink, on transparent paper
  alpha.forEach<cv::Vec4b>([&](cv::Vec4b& p, const int* pos) {
    p = cv::Vec4b(0, 0, 0, static_cast<std::uint8_t>(255 - gray.at<std::uint8_t>(pos[0], pos[1])));
  });
  write(dir / "alpha.png", alpha);
  cv::Mat wide;
  gray.convertTo(wide, CV_16U, 257.0);
  write(dir / "gray16.png", wide);
}

void truth(const fs::path& doc, int size, const fs::path& dir) {
  fs::create_directories(dir);
  const inklearn::glyph::PixelGlyph g = inklearn::glyph::to_pixels(inklearn::glyph::load_glyph(doc), size, size);
  cv::Mat labels(size, size, CV_16UC1, cv::Scalar(0));
  for (std::size_t k = 0; k < g.outlines.size(); ++k) {
    const std::vector<std::uint8_t> in = inklearn::glyph::inside_mask(g.outlines[k], size, size);
    for (int r = 0; r < size; ++r)
      for (int c = 0; c < size; ++c)
        if (in[static_cast<std::size_t>(r * size + c)])
          labels.at<std::uint16_t>(r, c) = static_cast<std::uint16_t>(k + 1);
  }
  write(dir / "labels.png", labels);
  nlohmann::json medians = nlohmann::json::array();
  for (const auto& m : g.medians) {
    nlohmann::json pts = nlohmann::json::array();
    for (Eigen::Index i = 0; i < m.rows(); ++i) pts.push_back({m(i, 0), m(i, 1)});
    medians.push_back(pts);
  }
  std::ofstream(dir / "medians.json") << nlohmann::json{{"medians", medians}}.dump() << "\n";
  std::reverse(medians[0].begin(), medians[0].end());
  std::ofstream(dir / "reversed1.json") << nlohmann::json{{"medians", medians}}.dump() << "\n";
}

int check(const fs::path& dir, double min_iou, double min_half_iou, double max_end_error) {
  const cv::Mat demo = read_gray(dir / "demonstration.png"), sim = read_gray(dir / "simulated.png"),
                gen = read_gray(dir / "generalised.png");
  const double iou = ink_iou(demo, sim);
  cv::Mat half, reference(demo.size(), CV_8UC1, cv::Scalar(255));
  cv::resize(demo, half, cv::Size(demo.cols / 2, demo.rows / 2), 0, 0, cv::INTER_AREA);
  half.copyTo(reference(cv::Rect(demo.cols / 4, demo.rows / 4, half.cols, half.rows)));
  const double half_iou = ink_iou(reference, gen);
  bool ok = true;
  std::cout << "ink IoU " << iou << " (bound >= " << min_iou << ")\nhalf-size ink IoU " << half_iou
            << " (bound >= " << min_half_iou << ")\n";
  ok = ok && iou >= min_iou && half_iou >= min_half_iou;
  int strokes = 0;
  for (const auto& e : fs::directory_iterator(dir / "strokes")) {
    const Eigen::MatrixXd learnt = inklearn::host::read_points_csv(e.path() / "learnt.csv");
    const Eigen::MatrixXd repro = inklearn::host::read_points_csv(e.path() / "reproduction.csv");
    double length = 0.0;
    for (Eigen::Index i = 1; i < learnt.rows(); ++i)
      length += (learnt.block(i, 1, 1, 2) - learnt.block(i - 1, 1, 1, 2)).norm();
    const double end = (repro.block(repro.rows() - 1, 1, 1, 2) - learnt.block(learnt.rows() - 1, 1, 1, 2)).norm();
    const bool finite = learnt.allFinite() && repro.allFinite();
    std::cout << "stroke " << e.path().filename().string() << ": DMP end error " << end << " px = " << end / length
              << " of " << length << " px (bound < " << max_end_error << ")\n";
    ok = ok && finite && end / length < max_end_error;
    ++strokes;
  }
  ok = ok && strokes > 0;
  if (!ok) std::cout << "FAILED\n";
  return ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const std::string cmd = argc > 1 ? argv[1] : "";
    if (cmd == "fixtures" && argc == 4) {
      fixtures(argv[2], argv[3]);
      return 0;
    }
    if (cmd == "truth" && argc == 5) {
      truth(argv[2], std::stoi(argv[3]), argv[4]);
      return 0;
    }
    if (cmd == "check" && argc == 9 && std::string(argv[3]) == "--min-iou" &&
        std::string(argv[5]) == "--min-half-iou" && std::string(argv[7]) == "--max-end-error")
      return check(argv[2], std::stod(argv[4]), std::stod(argv[6]), std::stod(argv[8]));
    std::cerr << "usage: inklearn_character_check fixtures DIR SOURCE_PNG\n"
                 "       inklearn_character_check truth DOC SIZE DIR\n"
                 "       inklearn_character_check check RESULTS --min-iou A --min-half-iou B --max-end-error C\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "inklearn_character_check: " << e.what() << "\n";
    return 1;
  }
}
