// Rendering of plot::Figure with OpenCV: a white canvas, grid, data elements clipped to the
// plot area, then axes, ticks, labels, title and a legend in the emptiest corner.
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include <Eigen/Eigenvalues>
#include "io/codecs.hpp"
#include <opencv2/imgproc.hpp>

#include "inklearn/core/errors.hpp"
#include "inklearn/host/plot.hpp"

namespace inklearn::host::plot {
namespace {

constexpr int kShift = 4;  // sub-pixel bits for OpenCV drawing
constexpr int kSubInt = 1 << kShift;
constexpr double kSub = kSubInt;
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kFontScale = 0.45;
const cv::Scalar kText(0, 0, 0), kGrid(225, 225, 225), kFrame(90, 90, 90);

cv::Scalar bgr(Color c) { return {static_cast<double>(c.b), static_cast<double>(c.g), static_cast<double>(c.r)}; }

// Data bounds -> pixel mapping of the plot rectangle (y up, or down for image frames).
struct Mapping {
  cv::Rect area;
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  bool y_down = false;
  std::vector<double> x_ticks, y_ticks;
  cv::Point2d px(double x, double y) const {
    const double fy = (y - y0) / (y1 - y0) * area.height;
    return {area.x + (x - x0) / (x1 - x0) * area.width, y_down ? area.y + fy : area.y + area.height - fy};
  }
  cv::Point fixed(double x, double y) const {
    const cv::Point2d p = px(x, y);
    return {static_cast<int>(std::lround(p.x * kSub)), static_cast<int>(std::lround(p.y * kSub))};
  }
};

struct Bounds {
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  void add(double x, double y) {
    if (!std::isfinite(x) || !std::isfinite(y)) return;
    x0 = std::min(x0, x);
    x1 = std::max(x1, x);
    y0 = std::min(y0, y);
    y1 = std::max(y1, y);
  }
  void add_rows(const Eigen::MatrixXd& xy) {
    for (Eigen::Index i = 0; i < xy.rows(); ++i) add(xy(i, 0), xy(i, 1));
  }
};

Bounds data_bounds(const std::vector<Figure::Element>& elements) {
  Bounds b;
  for (const auto& e : elements) {
    b.add_rows(e.xy);
    b.add_rows(e.upper);
    for (std::size_t i = 0; i < e.covariances.size(); ++i) {
      const auto& c = e.covariances[i];
      const Eigen::Index r = static_cast<Eigen::Index>(i);
      const double dx = e.n_sigma * std::sqrt(std::max(c(0, 0), 0.0)),
                   dy = e.n_sigma * std::sqrt(std::max(c(1, 1), 0.0));
      b.add(e.xy(r, 0) - dx, e.xy(r, 1) - dy);
      b.add(e.xy(r, 0) + dx, e.xy(r, 1) + dy);
    }
  }
  if (!(b.x0 <= b.x1)) b = Bounds{0, 1, 0, 1};
  return b;
}

// `min_y_span`: the y range is widened about its centre to at least this; `integer_x`: x ticks at
// whole numbers only.
Mapping make_mapping(const Bounds& b, cv::Rect area, bool equal_aspect, bool y_down, double min_y_span,
                     bool integer_x) {
  Mapping m;
  m.area = area;
  m.y_down = y_down;
  double w = std::max(b.x1 - b.x0, 1e-12), h = std::max({b.y1 - b.y0, min_y_span, 1e-12});
  if (equal_aspect) {  // grow the tighter axis so one data unit is as long on both
    const double scale = std::max(w / area.width, h / area.height);
    w = scale * area.width;
    h = scale * area.height;
  }
  const double cx = 0.5 * (b.x0 + b.x1), cy = 0.5 * (b.y0 + b.y1);
  m.x0 = cx - 0.53 * w;
  m.x1 = cx + 0.53 * w;  // 3% padding on each side
  m.y0 = cy - 0.53 * h;
  m.y1 = cy + 0.53 * h;
  m.x_ticks = nice_ticks(m.x0, m.x1, 6, integer_x ? 1.0 : 0.0);
  m.y_ticks = nice_ticks(m.y0, m.y1);
  return m;
}

// Blends `color` into `img` wherever `mask` is set, with opacity alpha (union, no accumulation).
void blend(cv::Mat& img, const cv::Mat& mask, Color color, double alpha) {
  const double c[3] = {static_cast<double>(color.b), static_cast<double>(color.g), static_cast<double>(color.r)};
  for (int r = 0; r < img.rows; ++r) {
    auto* px = img.ptr<cv::Vec3b>(r);
    const auto* m = mask.ptr<std::uint8_t>(r);
    for (int col = 0; col < img.cols; ++col) {
      if (m[col] == 0) continue;
      const double a = alpha * m[col] / 255.0;
      for (int k = 0; k < 3; ++k) px[col][k] = cv::saturate_cast<std::uint8_t>((1.0 - a) * px[col][k] + a * c[k]);
    }
  }
}

void draw_polyline(cv::Mat& img, const std::vector<cv::Point>& pts, cv::Scalar color, int thickness, LineStyle style) {
  if (pts.size() < 2) return;
  if (style == LineStyle::kSolid) {
    cv::polylines(img, pts, false, color, thickness, cv::LINE_AA, kShift);
    return;
  }
  const double on = 9.0 * kSub, off = 6.0 * kSub;  // dash pattern in fixed-point pixels
  double phase = 0.0;
  for (std::size_t i = 1; i < pts.size(); ++i) {
    const cv::Point2d a(pts[i - 1]), b(pts[i]);
    const double len = cv::norm(b - a);
    double s = 0.0;
    while (s < len) {
      const bool drawing = phase < on;
      const double step = std::min(len - s, drawing ? on - phase : on + off - phase);
      if (drawing) {
        const cv::Point2d p = a + (b - a) * (s / len), q = a + (b - a) * ((s + step) / len);
        cv::line(img, cv::Point(cvRound(p.x), cvRound(p.y)), cv::Point(cvRound(q.x), cvRound(q.y)), color, thickness,
                 cv::LINE_AA, kShift);
      }
      s += step;
      phase = std::fmod(phase + step, on + off);
    }
  }
}

void draw_element(cv::Mat& img, const Figure::Element& e, const Mapping& m) {
  std::vector<cv::Point> pts;
  for (Eigen::Index i = 0; i < e.xy.rows(); ++i) pts.push_back(m.fixed(e.xy(i, 0), e.xy(i, 1)));
  const int thickness = std::max(1, static_cast<int>(std::lround(e.size)));
  switch (e.kind) {
    case Figure::Kind::kLine:
      draw_polyline(img, pts, bgr(e.color), thickness, e.style);
      break;
    case Figure::Kind::kPoint:
      for (std::size_t i = 0; i < pts.size(); ++i)
        cv::circle(img, pts[i], static_cast<int>(std::lround(e.size * kSub)),
                   bgr(e.colors.empty() ? e.color : e.colors[i]), cv::FILLED, cv::LINE_AA, kShift);
      break;
    case Figure::Kind::kArrow: {
      const double length = cv::norm(cv::Point2d(pts[1] - pts[0])) / kSub;  // pixels
      if (length > 0.5)
        cv::arrowedLine(img, pts[0], pts[1], bgr(e.color), thickness, cv::LINE_AA, kShift, std::min(0.9, 7.0 / length));
      break;
    }
    case Figure::Kind::kEllipses: {
      cv::Mat mask = cv::Mat::zeros(img.size(), CV_8U);
      const double sx = m.area.width / (m.x1 - m.x0), sy = m.area.height / (m.y1 - m.y0);
      for (std::size_t i = 0; i < e.covariances.size(); ++i) {
        Eigen::Matrix2d c = e.covariances[i].topLeftCorner<2, 2>();
        c(0, 0) *= sx * sx;
        c(1, 1) *= sy * sy;
        c(0, 1) *= (m.y_down ? sx : -sx) * sy;
        c(1, 0) = c(0, 1);  // pixel frame
        const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(c);
        const Eigen::Vector2d major = es.eigenvectors().col(1);
        const double a = e.n_sigma * std::sqrt(std::max(es.eigenvalues()[1], 0.0));
        const double b = e.n_sigma * std::sqrt(std::max(es.eigenvalues()[0], 0.0));
        const double angle = std::atan2(major.y(), major.x()) * 180.0 / M_PI;
        cv::ellipse(mask, pts[i], cv::Size(cvRound(a * kSub), cvRound(b * kSub)), angle, 0, 360, 255, cv::FILLED,
                    cv::LINE_AA, kShift);
      }
      blend(img, mask, e.color, e.alpha);
      break;
    }
    case Figure::Kind::kBand: {
      if (e.xy.rows() + e.upper.rows() < 3) break;  // nothing to fill (e.g. a legend entry)
      for (Eigen::Index i = e.upper.rows() - 1; i >= 0; --i) pts.push_back(m.fixed(e.upper(i, 0), e.upper(i, 1)));
      cv::Mat mask = cv::Mat::zeros(img.size(), CV_8U);
      cv::fillPoly(mask, std::vector<std::vector<cv::Point>>{pts}, 255, cv::LINE_AA, kShift);
      blend(img, mask, e.color, e.alpha);
      break;
    }
  }
}

void put_text(cv::Mat& img, const std::string& text, cv::Point origin, double scale = kFontScale) {
  cv::putText(img, text, origin, kFont, scale, kText, 1, cv::LINE_AA);
}

cv::Size text_size(const std::string& text, double scale = kFontScale) {
  int baseline = 0;
  return cv::getTextSize(text, kFont, scale, 1, &baseline);
}

void draw_axes(cv::Mat& img, const Mapping& m, const std::string& x_label, const std::string& y_label) {
  const cv::Rect& a = m.area;
  const auto step = [](const std::vector<double>& t) { return t.size() > 1 ? t[1] - t[0] : 0.0; };
  for (const double t : m.x_ticks) {
    const int x = cvRound(m.px(t, m.y0).x);
    cv::line(img, {x, a.y + a.height}, {x, a.y + a.height + 5}, kFrame, 1);
    const std::string s = tick_label(t, step(m.x_ticks));
    put_text(img, s, {x - text_size(s).width / 2, a.y + a.height + 20});
  }
  int widest = 0;  // of the y tick labels
  for (const double t : m.y_ticks) {
    const int y = cvRound(m.px(m.x0, t).y);
    cv::line(img, {a.x - 5, y}, {a.x, y}, kFrame, 1);
    const std::string s = tick_label(t, step(m.y_ticks));
    widest = std::max(widest, text_size(s).width);
    put_text(img, s, {a.x - 9 - text_size(s).width, y + text_size(s).height / 2});
  }
  cv::rectangle(img, a, kFrame, 1);
  if (!x_label.empty()) put_text(img, x_label, {a.x + a.width / 2 - text_size(x_label).width / 2, a.y + a.height + 42});
  if (!y_label.empty()) {  // rotated by 90 degrees: draw on a strip, rotate, paste
    const cv::Size s = text_size(y_label);
    cv::Mat strip(s.height + 8, s.width + 4, CV_8UC3, cv::Scalar(255, 255, 255));
    put_text(strip, y_label, {2, s.height + 2});
    cv::Mat rotated;
    cv::rotate(strip, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
    const int x = std::max(0, std::min(a.x - 70, a.x - 13 - widest - rotated.cols));  // left of the tick labels
    const int y = std::max(0, a.y + a.height / 2 - rotated.rows / 2);
    if (x + rotated.cols <= img.cols && y + rotated.rows <= img.rows)
      rotated.copyTo(img(cv::Rect(x, y, rotated.cols, rotated.rows)));
  }
}

void draw_grid(cv::Mat& img, const Mapping& m) {
  for (const double t : m.x_ticks) {
    const int x = cvRound(m.px(t, m.y0).x);
    cv::line(img, {x, m.area.y}, {x, m.area.y + m.area.height}, kGrid, 1);
  }
  for (const double t : m.y_ticks) {
    const int y = cvRound(m.px(m.x0, t).y);
    cv::line(img, {m.area.x, y}, {m.area.x + m.area.width, y}, kGrid, 1);
  }
}

constexpr int kRowH = 18, kSampleW = 28, kPad = 8;

struct Legend {
  std::vector<const Figure::Element*> entries;
  cv::Size box;
};

Legend legend_layout(const std::vector<Figure::Element>& elements) {
  Legend l;
  int text_w = 0;
  for (const auto& e : elements)
    if (!e.label.empty()) {
      l.entries.push_back(&e);
      text_w = std::max(text_w, text_size(e.label).width);
    }
  l.box = cv::Size(kPad * 3 + kSampleW + text_w, kPad * 2 + kRowH * static_cast<int>(l.entries.size()));
  return l;
}

// A plot corner where the legend covers no drawn point, if there is one.
std::optional<cv::Rect> free_corner(const Legend& legend, const std::vector<Figure::Element>& elements,
                                    const Mapping& m) {
  const cv::Rect& a = m.area;
  const cv::Size& b = legend.box;
  const cv::Point corners[] = {{a.x + a.width - b.width - 8, a.y + 8},
                               {a.x + 8, a.y + 8},
                               {a.x + a.width - b.width - 8, a.y + a.height - b.height - 8},
                               {a.x + 8, a.y + a.height - b.height - 8}};
  for (const auto& c : corners) {
    const cv::Rect r(c, b);
    bool covers = false;
    for (const auto& e : elements)
      for (Eigen::Index i = 0; i < e.xy.rows() && !covers; ++i)
        covers = r.contains(cv::Point(m.px(e.xy(i, 0), e.xy(i, 1))));
    if (!covers) return r;
  }
  return std::nullopt;
}

void draw_legend(cv::Mat& img, const Legend& legend, const cv::Rect& box) {
  cv::rectangle(img, box, cv::Scalar(255, 255, 255), cv::FILLED);
  cv::rectangle(img, box, kFrame, 1);
  for (std::size_t i = 0; i < legend.entries.size(); ++i) {
    const auto& e = *legend.entries[i];
    const int y = box.y + kPad + kRowH * static_cast<int>(i) + kRowH / 2;
    const int x = box.x + kPad;
    if (e.kind == Figure::Kind::kLine || e.kind == Figure::Kind::kArrow) {
      draw_polyline(img, {cv::Point(x * kSubInt, y * kSubInt), cv::Point((x + kSampleW) * kSubInt, y * kSubInt)},
                    bgr(e.color), std::max(1, static_cast<int>(std::lround(e.size))), e.style);
    } else if (e.kind == Figure::Kind::kPoint) {
      cv::circle(img, {x + kSampleW / 2, y}, std::max(2, static_cast<int>(e.size)),
                 bgr(e.colors.empty() ? e.color : e.colors.front()), cv::FILLED, cv::LINE_AA);
    } else {
      cv::Mat mask = cv::Mat::zeros(img.size(), CV_8U);
      cv::rectangle(mask, cv::Rect(x, y - 6, kSampleW, 12), 255, cv::FILLED);
      blend(img, mask, e.color, e.alpha);
    }
    put_text(img, e.label, {x + kSampleW + kPad, y + 5});
  }
}

void write_png(const cv::Mat& img, const std::filesystem::path& file) {
  bool ok = false;
  try {
    ok = codecs::write(file.string(), img);
  } catch (const cv::Exception& e) {
    throw DataError(file.string() + ": cannot write the PNG: " + e.what());
  }
  if (!ok) throw DataError(file.string() + ": cannot write the PNG");
}

}  // namespace

// Draws a Figure onto a new BGR image (a friend of Figure: it reads the private settings).
struct FigureRenderer {
  static cv::Mat render(const Figure& f);
};

Figure::Figure(int width, int height) : width_(width), height_(height) {
  if (width < 200 || height < 150)
    throw DataError("figure: size " + std::to_string(width) + " x " + std::to_string(height) +
                    " is too small (minimum 200 x 150)");
}

void Figure::set_labels(std::string x_label, std::string y_label) {
  x_label_ = std::move(x_label);
  y_label_ = std::move(y_label);
}

void Figure::add_line(const Eigen::MatrixXd& xy, Color color, double thickness, std::string label, LineStyle style) {
  elements_.push_back({Kind::kLine, color, thickness, 1.0, 1.0, style, std::move(label), xy.leftCols(2), {}, {}, {}});
}

void Figure::add_point(const Eigen::Vector2d& xy, Color color, double radius, std::string label) {
  elements_.push_back(
      {Kind::kPoint, color, radius, 1.0, 1.0, LineStyle::kSolid, std::move(label), xy.transpose(), {}, {}, {}});
}

void Figure::add_points(const Eigen::MatrixXd& xy, std::vector<Color> colors, double radius, std::string label) {
  if (colors.empty() || (colors.size() != 1 && static_cast<Eigen::Index>(colors.size()) != xy.rows()))
    throw DataError("figure: " + std::to_string(colors.size()) + " colours for " + std::to_string(xy.rows()) +
                    " points (give 1 or one per point)");
  const Color first = colors.front();
  if (colors.size() == 1) colors.clear();
  elements_.push_back({Kind::kPoint,
                       first,
                       radius,
                       1.0,
                       1.0,
                       LineStyle::kSolid,
                       std::move(label),
                       xy.leftCols(2),
                       {},
                       {},
                       std::move(colors)});
}

void Figure::add_arrow(const Eigen::Vector2d& from, const Eigen::Vector2d& to, Color color, double thickness,
                       std::string label) {
  Eigen::MatrixXd xy(2, 2);
  xy << from.transpose(), to.transpose();
  elements_.push_back({Kind::kArrow, color, thickness, 1.0, 1.0, LineStyle::kSolid, std::move(label), xy, {}, {}, {}});
}

void Figure::add_ellipse_band(const Eigen::MatrixXd& centres, const std::vector<Eigen::MatrixXd>& covariances,
                              double n_sigma, Color color, double alpha, std::string label) {
  if (static_cast<Eigen::Index>(covariances.size()) != centres.rows())
    throw DataError("figure: " + std::to_string(covariances.size()) + " covariances for " +
                    std::to_string(centres.rows()) + " band centres");
  elements_.push_back({Kind::kEllipses,
                       color,
                       1.0,
                       alpha,
                       n_sigma,
                       LineStyle::kSolid,
                       std::move(label),
                       centres.leftCols(2),
                       {},
                       covariances,
                       {}});
}

void Figure::add_band(const Eigen::MatrixXd& lower, const Eigen::MatrixXd& upper, Color color, double alpha,
                      std::string label) {
  elements_.push_back({Kind::kBand,
                       color,
                       1.0,
                       alpha,
                       1.0,
                       LineStyle::kSolid,
                       std::move(label),
                       lower.leftCols(2),
                       upper.leftCols(2),
                       {},
                       {}});
}

cv::Mat FigureRenderer::render(const Figure& f) {
  const int width = f.width_, height = f.height_;
  const std::string& title = f.title_;
  const std::vector<Figure::Element>& elements = f.elements_;
  cv::Mat img(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::Rect area(84, title.empty() ? 16 : 40, width - 84 - 20, height - (title.empty() ? 16 : 40) - 60);
  const Bounds bounds = data_bounds(elements);
  Mapping m = make_mapping(bounds, area, f.equal_aspect_, f.y_down_, f.min_y_span_, f.integer_x_);
  // The legend sits in an empty plot corner, or else to the right of a narrowed plot area.
  const Legend legend = legend_layout(elements);
  std::optional<cv::Rect> legend_box;
  if (!legend.entries.empty()) {
    legend_box = free_corner(legend, elements, m);
    if (!legend_box && area.width - legend.box.width - 12 >= 100) {
      area.width -= legend.box.width + 12;
      m = make_mapping(bounds, area, f.equal_aspect_, f.y_down_, f.min_y_span_, f.integer_x_);
      legend_box = cv::Rect(cv::Point(area.x + area.width + 12, area.y), legend.box);
    } else if (!legend_box) {
      legend_box = cv::Rect(cv::Point(area.x + area.width - legend.box.width - 8, area.y + 8), legend.box);
    }
  }
  draw_grid(img, m);
  for (const auto& e : elements) draw_element(img, e, m);
  // Clip: clear everything drawn outside the plot area, then draw the frame and text.
  const cv::Scalar white(255, 255, 255);
  cv::rectangle(img, cv::Rect(0, 0, width, area.y), white, cv::FILLED);
  cv::rectangle(img, cv::Rect(0, area.y + area.height, width, height - area.y - area.height), white, cv::FILLED);
  cv::rectangle(img, cv::Rect(0, 0, area.x, height), white, cv::FILLED);
  cv::rectangle(img, cv::Rect(area.x + area.width, 0, width - area.x - area.width, height), white, cv::FILLED);
  draw_axes(img, m, f.x_label_, f.y_label_);
  if (!title.empty()) put_text(img, title, {width / 2 - text_size(title, 0.6).width / 2, 26}, 0.6);
  if (legend_box) draw_legend(img, legend, *legend_box);
  return img;
}

void Figure::save_png(const std::filesystem::path& file) const { write_png(FigureRenderer::render(*this), file); }

void save_png_grid(const std::vector<Figure>& panels, int columns, const std::filesystem::path& file) {
  if (panels.empty() || columns < 1)
    throw DataError(file.string() + ": a figure grid needs at least one panel and one column");
  std::vector<cv::Mat> images;
  int cell_w = 0, cell_h = 0;
  for (const auto& p : panels) {
    images.push_back(FigureRenderer::render(p));
    cell_w = std::max(cell_w, images.back().cols);
    cell_h = std::max(cell_h, images.back().rows);
  }
  const int n = static_cast<int>(images.size());
  const int cols = std::min(columns, n), rows = (n + cols - 1) / cols;
  cv::Mat grid(rows * cell_h, cols * cell_w, CV_8UC3, cv::Scalar(255, 255, 255));
  for (int i = 0; i < n; ++i)
    images[static_cast<std::size_t>(i)].copyTo(
        grid(cv::Rect((i % cols) * cell_w, (i / cols) * cell_h, images[static_cast<std::size_t>(i)].cols,
                      images[static_cast<std::size_t>(i)].rows)));
  write_png(grid, file);
}

}  // namespace inklearn::host::plot
