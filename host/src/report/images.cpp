// Thumbnails and inline pictures of the report (see images.hpp).
#include "report/images.hpp"

#include <algorithm>
#include <fstream>
#include <iterator>
#include <system_error>
#include <vector>

#include "io/codecs.hpp"
#include <opencv2/imgproc.hpp>

namespace inklearn::host::report {

std::string base64(const unsigned char* data, std::size_t size) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  for (std::size_t i = 0; i < size; i += 3) {
    const unsigned b0 = data[i], b1 = i + 1 < size ? data[i + 1] : 0u, b2 = i + 2 < size ? data[i + 2] : 0u;
    const unsigned triple = (b0 << 16) | (b1 << 8) | b2;
    out += k[(triple >> 18) & 63];
    out += k[(triple >> 12) & 63];
    out += i + 1 < size ? k[(triple >> 6) & 63] : '=';
    out += i + 2 < size ? k[triple & 63] : '=';
  }
  return out;
}

std::string thumbnail_uri(const std::filesystem::path& file, int size, bool gray) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) return "";
  cv::Mat image = codecs::read(file.string(), gray ? cv::IMREAD_GRAYSCALE : cv::IMREAD_COLOR);
  if (image.empty()) return "";
  const double scale = std::min(1.0, static_cast<double>(size) / std::max(image.cols, image.rows));
  if (scale < 1.0) {
    cv::Mat small;
    cv::resize(image, small, cv::Size(), scale, scale, cv::INTER_AREA);
    image = small;
  }
  std::vector<unsigned char> png;
  if (!codecs::encode(".png", image, png, {cv::IMWRITE_PNG_COMPRESSION, 6})) return "";
  return "data:image/png;base64," + base64(png.data(), png.size());
}

std::string png_file_uri(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return "";
  const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.empty()) return "";
  return "data:image/png;base64," + base64(bytes.data(), bytes.size());
}

}  // namespace inklearn::host::report
