#include "io/image.hpp"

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

}  // namespace

LoadedImage load_gray_image(const std::filesystem::path& file) {
  const std::string name = file.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) throw DataError(name + ": no such image file");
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
