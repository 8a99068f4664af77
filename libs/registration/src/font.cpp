// Font renderings of a character with OpenCV's FreeType module (see synth.hpp).
#include <opencv2/freetype.hpp>
#include <opencv2/imgproc.hpp>

#include "inklearn/core/errors.hpp"
#include "inklearn/core/rng.hpp"
#include "inklearn/registration/synth.hpp"

namespace inklearn::registration {

GrayImage render_font(const std::string& text, const std::filesystem::path& font, std::uint64_t seed,
                      const FontOptions& options) {
  if (options.image_size < 16 || !(options.size_min > 0 && options.size_min <= options.size_max)) {
    throw DataError("render_font: needs image_size >= 16 and 0 < size_min <= size_max");
  }
  cv::Ptr<cv::freetype::FreeType2> ft = cv::freetype::createFreeType2();
  try {
    ft->loadFontData(font.string(), 0);
  } catch (const cv::Exception& e) {
    throw DataError("render_font: cannot load the font " + font.string() + ": " + e.what());
  }
  Rng rng(seed);
  const int n = options.image_size;
  const int height = static_cast<int>(n * (options.size_min + (options.size_max - options.size_min) * rng.uniform()));
  const double dx = options.offset * n * (2 * rng.uniform() - 1);
  const double dy = options.offset * n * (2 * rng.uniform() - 1);
  // Draw once at the origin to find the ink's box, then centre it (plus the offset).
  // (The FreeType module draws on 3-channel images only.)
  cv::Mat probe(2 * n, 2 * n, CV_8UC3, cv::Scalar::all(255));
  ft->putText(probe, text, {n / 2, n / 2}, height, cv::Scalar::all(0), -1, cv::LINE_AA, false);
  cv::Mat gray;
  cv::cvtColor(probe, gray, cv::COLOR_BGR2GRAY);
  const cv::Mat ink = gray < 128;
  const cv::Rect box = cv::boundingRect(ink);
  if (box.area() == 0) throw DataError("render_font: " + font.string() + " draws no ink for \"" + text + "\"");
  const int ox = static_cast<int>(std::lround(n / 2.0 + dx - (box.x + box.width / 2.0) + n / 2.0));
  const int oy = static_cast<int>(std::lround(n / 2.0 + dy - (box.y + box.height / 2.0) + n / 2.0));
  cv::Mat image(n, n, CV_8UC3, cv::Scalar::all(255));
  ft->putText(image, text, {ox, oy}, height, cv::Scalar::all(0), -1, cv::LINE_AA, false);
  cv::cvtColor(image, image, cv::COLOR_BGR2GRAY);
  GrayImage out;
  out.width = n;
  out.height = n;
  out.pixels.assign(image.datastart, image.dataend);
  return out;
}

std::filesystem::path lxgw_wenkai_font() {
  for (const char* p : {"/usr/share/fonts/truetype/lxgw-wenkai/LXGWWenKai-Regular.ttf",
                        "/usr/share/fonts/truetype/lxgw/LXGWWenKai-Regular.ttf"}) {
    if (std::filesystem::exists(p)) return p;
  }
  throw DataError("LXGW WenKai is not installed (apt-get install fonts-lxgw-wenkai)");
}

}  // namespace inklearn::registration
