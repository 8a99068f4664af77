// Images of the character pipeline: reading the demonstration (with conversion to 8-bit gray),
// rendering it from outlines, writing PNGs and scaling an image about a centre.
#include <cstring>

#include <opencv2/imgproc.hpp>
#include "io/codecs.hpp"

#include "inklearn/core/errors.hpp"
#include "inklearn/glyph/glyph.hpp"
#include "io/image.hpp"
#include "pipelines/character/character.hpp"

namespace inklearn::host::character {
namespace {

/// Most pixels of an image the character pipeline learns from (see read_image).
constexpr std::size_t kMaxLearntPixels = std::size_t{4096} * 4096;

GrayImage from_mat(const cv::Mat& m) {
  GrayImage g;
  g.width = m.cols;
  g.height = m.rows;
  g.pixels.resize(static_cast<std::size_t>(m.cols) * static_cast<std::size_t>(m.rows));
  for (int r = 0; r < m.rows; ++r)
    std::memcpy(&g.pixels[static_cast<std::size_t>(r) * m.cols], m.ptr<std::uint8_t>(r), m.cols);
  return g;
}

cv::Mat to_mat(const GrayImage& g) {
  return cv::Mat(g.height, g.width, CV_8U, const_cast<std::uint8_t*>(g.pixels.data())).clone();
}

}  // namespace

InputImage read_image(const std::filesystem::path& file) {
  check_image_header(file, "cannot read the image");
  cv::Mat m;
  try {
    m = codecs::read(file.string(), cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw DataError(file.string() + ": cannot read the image: " + e.what());
  }
  if (m.empty()) throw DataError(file.string() + ": cannot read the image (missing, not an image, or corrupt)");
  InputImage in;
  const auto size_text = std::to_string(m.cols) + "x" + std::to_string(m.rows);
  if (m.depth() == CV_16U) {
    m.convertTo(m, CV_8U, 1.0 / 257.0);
    in.notes.push_back("16-bit image (" + size_text + ") scaled to 8 bits (value / 257)");
  } else if (m.depth() != CV_8U) {
    throw DataError(file.string() + ": unsupported pixel type (OpenCV depth " + std::to_string(m.depth()) +
                    "); give an 8- or 16-bit gray or colour image");
  }
  if (m.channels() == 4) {  // composite over white paper: gray = alpha * colour + (1 - alpha) * 255
    std::vector<cv::Mat> ch;
    cv::split(m, ch);
    cv::Mat colour, gray, alpha;
    cv::merge(std::vector<cv::Mat>{ch[0], ch[1], ch[2]}, colour);
    cv::cvtColor(colour, gray, cv::COLOR_BGR2GRAY);
    ch[3].convertTo(alpha, CV_32F, 1.0 / 255.0);
    cv::Mat g32;
    gray.convertTo(g32, CV_32F);
    g32 = g32.mul(alpha) + (1.0 - alpha) * 255.0;
    g32.convertTo(m, CV_8U);
    in.notes.push_back("colour image with alpha converted to gray (ITU-R BT.601 luma over white paper)");
  } else if (m.channels() == 3) {
    cv::cvtColor(m, m, cv::COLOR_BGR2GRAY);
    in.notes.push_back("colour image converted to gray (ITU-R BT.601 luma)");
  } else if (m.channels() == 2) {  // gray + alpha
    std::vector<cv::Mat> ch;
    cv::split(m, ch);
    cv::Mat g32, alpha;
    ch[0].convertTo(g32, CV_32F);
    ch[1].convertTo(alpha, CV_32F, 1.0 / 255.0);
    g32 = g32.mul(alpha) + (1.0 - alpha) * 255.0;
    g32.convertTo(m, CV_8U);
    in.notes.push_back("gray image with alpha composited over white paper");
  } else if (m.channels() != 1) {
    throw DataError(file.string() + ": unsupported image with " + std::to_string(m.channels()) + " channels");
  }
  // The learning's memory and time grow with the ink's pixels: 2048 x 2048 takes about 0.9 GB and
  // 8 s, 8000 x 8000 would take about 14 GB and minutes.
  if (m.total() > kMaxLearntPixels)
    throw DataError(file.string() + ": the image is " + size_text + " px; the character pipeline learns at most " +
                    std::to_string(kMaxLearntPixels) +
                    " pixels (4096 x 4096, about 4 GB of memory): resize it (256 to 1024 px a side is plenty)");
  double darkest = 0, lightest = 0;
  cv::minMaxLoc(m, &darkest, &lightest);
  if (m.total() > 1 && lightest < 128)
    throw DataError(file.string() +
                    ": the image is all ink (no pixel lighter than mid-gray, so no paper to tell the "
                    "strokes from); is it inverted?");
  // Paper shows at the edges of a picture of writing; a frame mostly of ink is a negative
  // (white on black), whose "strokes" would be the paper around the character.
  if (m.rows > 2 && m.cols > 2) {
    const int frame = 2 * (m.rows + m.cols) - 4;
    const int dark = cv::countNonZero(m.row(0) < 128) + cv::countNonZero(m.row(m.rows - 1) < 128) +
                     cv::countNonZero(m.col(0).rowRange(1, m.rows - 1) < 128) +
                     cv::countNonZero(m.col(m.cols - 1).rowRange(1, m.rows - 1) < 128);
    if (2 * dark > frame)
      throw DataError(file.string() + ": " + std::to_string((100 * dark + frame / 2) / frame) +
                      " % of the pixels along the image's edge are ink (darker than mid-gray); inklearn reads "
                      "dark ink on light paper: is the image inverted (white on black)?");
  }
  in.image = from_mat(m);
  return in;
}

std::vector<int> read_label_image(const std::filesystem::path& file, int width, int height, int strokes) {
  check_image_header(file, "cannot read the label image");
  cv::Mat m;
  try {
    m = codecs::read(file.string(), cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw DataError(file.string() + ": cannot read the label image: " + e.what());
  }
  if (m.empty()) throw DataError(file.string() + ": cannot read the label image (missing, not an image, or corrupt)");
  if (m.channels() != 1 || (m.depth() != CV_16U && m.depth() != CV_8U))
    throw DataError(file.string() +
                    ": a stroke label image is one channel of 8 or 16 bits (0 = paper, k + 1 = stroke k)");
  if (m.cols != width || m.rows != height)
    throw DataError(file.string() + ": the label image is " + std::to_string(m.cols) + "x" + std::to_string(m.rows) +
                    ", the demonstration " + std::to_string(width) + "x" + std::to_string(height));
  if (cv::countNonZero(m) == 0)
    throw DataError(file.string() +
                    ": the label image labels no pixel (every value is 0 = paper); it should hold k + 1 on the ink "
                    "of stroke k");
  cv::Mat labels;
  m.convertTo(labels, CV_32S);
  double top = 0;
  cv::Point where;
  cv::minMaxLoc(labels, nullptr, &top, nullptr, &where);
  if (strokes > 0 && top > strokes)
    throw DataError(file.string() + ": pixel (" + std::to_string(where.x) + ", " + std::to_string(where.y) +
                    ") is labelled " + std::to_string(static_cast<int>(top)) + ", but the character has " +
                    std::to_string(strokes) + " strokes (labels 1 to " + std::to_string(strokes) +
                    ", 0 for paper; a white image is not a label image)");
  std::vector<int> out(static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
  for (int r = 0; r < height; ++r)
    std::memcpy(&out[static_cast<std::size_t>(r) * width], labels.ptr<int>(r), sizeof(int) * width);
  return out;
}

GrayImage render_outlines(const nlohmann::json& stroke_data, int size, const std::string& source) {
  // A study's variants of one character render one document, one run after another: the last
  // rendering is kept per thread and reused for an equal document at the same size (`source`
  // only names the document in errors).
  struct Last {
    nlohmann::json stroke_data;
    int size = 0;
    GrayImage image;
    bool valid = false;
  };
  thread_local Last last;
  if (last.valid && last.size == size && last.stroke_data == stroke_data) return last.image;
  const glyph::Glyph g = glyph::parse_glyph(stroke_data, source);
  GrayImage image = glyph::rasterise(glyph::to_pixels(g, size, size));
  last.valid = false;
  last.stroke_data = stroke_data;
  last.size = size;
  last.image = image;
  last.valid = true;
  return image;
}

void write_image(const GrayImage& image, const std::filesystem::path& file) {
  bool ok = false;
  try {
    ok = codecs::write(file.string(), to_mat(image));
  } catch (const cv::Exception& e) {
    throw DataError(file.string() + ": cannot write the PNG: " + e.what());
  }
  if (!ok) throw DataError(file.string() + ": cannot write the PNG");
}

Eigen::AlignedBox2d ink_box(const GrayImage& image) {
  Eigen::AlignedBox2d box;
  for (int r = 0; r < image.height; ++r)
    for (int c = 0; c < image.width; ++c)
      if (image.pixels[static_cast<std::size_t>(r) * image.width + c] < 128) box.extend(Eigen::Vector2d(c, r));
  return box;
}

GrayImage scale_about(const GrayImage& image, const Eigen::Vector2d& centre, double k) {
  // A study's variants of one character scale one demonstration about one centre, one run after
  // another: the last scaling is kept per thread and reused for the same image (size and every
  // pixel), centre and factor (bit for bit).
  struct Last {
    GrayImage image, scaled;
    double parameters[3] = {0, 0, 0};
    bool valid = false;
  };
  thread_local Last last;
  const double parameters[3] = {centre.x(), centre.y(), k};
  if (last.valid && last.image.width == image.width && last.image.height == image.height &&
      last.image.pixels == image.pixels && std::memcmp(last.parameters, parameters, sizeof parameters) == 0)
    return last.scaled;
  // Each output pixel is the mean of s x s supersamples; supersample X has its centre at
  // p' = (X + 0.5) / s - 0.5 in the sample frame, which comes from p = C + (p' - C) / k.
  constexpr int s = 4;
  const double a = 1.0 / (s * k);
  const double bu = (0.5 / s - 0.5 - centre.x()) / k + centre.x();
  const double bv = (0.5 / s - 0.5 - centre.y()) / k + centre.y();
  const cv::Mat inverse = (cv::Mat_<double>(2, 3) << a, 0.0, bu, 0.0, a, bv);
  cv::Mat fine, out;
  cv::warpAffine(to_mat(image), fine, inverse, cv::Size(image.width * s, image.height * s),
                 cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_CONSTANT, cv::Scalar(255));
  cv::resize(fine, out, cv::Size(image.width, image.height), 0.0, 0.0, cv::INTER_AREA);
  last.valid = false;
  last.scaled = from_mat(out);
  last.image = image;
  std::memcpy(last.parameters, parameters, sizeof parameters);
  last.valid = true;
  return last.scaled;
}

}  // namespace inklearn::host::character
