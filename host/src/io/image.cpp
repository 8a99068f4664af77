#include "io/image.hpp"

#include <cstring>
#include <fstream>
#include <system_error>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "inklearn/core/errors.hpp"

namespace inklearn::host {
namespace {

// Composites the colour channels of a BGRA or gray+alpha image over white (255).
cv::Mat over_white(const cv::Mat& colour, const cv::Mat& alpha) {
  cv::Mat c, a, out;
  colour.convertTo(c, CV_32F);
  alpha.convertTo(a, CV_32F, 1.0 / 255.0);
  if (c.channels() == 3) cv::cvtColor(a, a, cv::COLOR_GRAY2BGR);
  cv::Mat white(c.size(), c.type(), cv::Scalar::all(255.0));
  out = c.mul(a) + white.mul(cv::Scalar::all(1.0) - a);
  out.convertTo(out, CV_8U);  // rounds and saturates
  return out;
}

std::uint32_t big_endian(const unsigned char* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) | std::uint32_t{p[3]};
}

}  // namespace

void check_image_header(const std::filesystem::path& file) {
  // PNG: an 8-byte signature, then the IHDR chunk (length, "IHDR", width, height, ...).
  unsigned char head[24] = {};
  std::ifstream in(file, std::ios::binary);
  if (!in.read(reinterpret_cast<char*>(head), sizeof head)) return;
  static const unsigned char kSignature[] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (std::memcmp(head, kSignature, sizeof kSignature) != 0 || std::memcmp(head + 12, "IHDR", 4) != 0) return;
  const std::uint64_t width = big_endian(head + 16), height = big_endian(head + 20);
  if (width * height > kMaxImagePixels)
    throw DataError(file.string() + ": the PNG header declares " + std::to_string(width) + " x " +
                    std::to_string(height) + " pixels, more than the " + std::to_string(kMaxImagePixels) +
                    " (8192 x 8192) an input image may have");
}

LoadedImage load_gray_image(const std::filesystem::path& file) {
  const std::string name = file.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) throw DataError(name + ": no such image file");
  check_image_header(file);
  cv::Mat m;
  try {
    m = cv::imread(name, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw DataError(name + ": not a readable image (" + e.what() + ")");
  }
  if (m.empty()) throw DataError(name + ": not a readable image (corrupt, truncated or an unknown format)");
  LoadedImage out;
  if (m.depth() == CV_16U) {
    m.convertTo(m, CV_8U, 1.0 / 257.0);
    out.notes.push_back("16-bit samples converted to 8-bit (value / 257)");
  } else if (m.depth() != CV_8U) {
    throw DataError(name + ": unsupported sample type (only 8- and 16-bit unsigned images are read; convert it first)");
  }
  if (m.channels() == 2 || m.channels() == 4) {
    std::vector<cv::Mat> planes;
    cv::split(m, planes);
    const cv::Mat alpha = planes.back();
    planes.pop_back();
    cv::Mat colour;
    cv::merge(planes, colour);
    m = over_white(colour, alpha);
    out.notes.push_back("alpha channel composited over white");
  }
  if (m.channels() == 3) {
    cv::cvtColor(m, m, cv::COLOR_BGR2GRAY);
    out.notes.push_back("colour converted to gray (0.299 R + 0.587 G + 0.114 B)");
  }
  if (!m.isContinuous()) m = m.clone();
  out.image.width = m.cols;
  out.image.height = m.rows;
  out.image.pixels.assign(m.datastart, m.dataend);
  return out;
}

}  // namespace inklearn::host
