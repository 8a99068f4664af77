// Character outlines (hanzi-writer-data): parsing, flattening, geometry tests and the
// scanline rasteriser. See glyph.hpp for the coordinate frames.
#include "inklearn/glyph/glyph.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "inklearn/core/errors.hpp"

namespace inklearn::glyph {
namespace {

// ---- SVG path parsing ------------------------------------------------------------------------

class PathParser {
 public:
  PathParser(const std::string& d, const std::string& where) : d_(d), where_(where) {}

  Path parse() {
    Path path;
    char command = 0;
    for (skip_separators(); pos_ < d_.size(); skip_separators()) {
      const char c = d_[pos_];
      if (std::isalpha(static_cast<unsigned char>(c))) {
        ++pos_;
        command = c;
        if (path.empty() && command != 'M') fail("the path must start with 'M', not '" + std::string(1, c) + "'");
        if (command == 'Z') {
          PathCommand close;
          close.op = PathCommand::Op::kClose;
          path.push_back(close);
          continue;
        }
        if (std::string("MLQC").find(command) == std::string::npos)
          fail(std::string("unsupported path command '") + c +
               "' (only absolute M, L, Q, C and Z are in the hanzi-writer-data format)");
      } else if (command == 0 || command == 'Z') {
        fail("a number without a command letter");
      }
      path.push_back(read_command(command));
      if (command == 'M') command = 'L';  // SVG: further pairs after M are line-to's
    }
    if (path.empty()) fail("the path is empty");
    return path;
  }

 private:
  PathCommand read_command(char command) {
    PathCommand cmd;
    int n = 1;
    switch (command) {
      case 'M':
        cmd.op = PathCommand::Op::kMove;
        break;
      case 'L':
        cmd.op = PathCommand::Op::kLine;
        break;
      case 'Q':
        cmd.op = PathCommand::Op::kQuad;
        n = 2;
        break;
      default:
        cmd.op = PathCommand::Op::kCubic;
        n = 3;
        break;
    }
    for (int k = 0; k < n; ++k) {
      const double x = read_number(command);
      const double y = read_number(command);
      cmd.points[static_cast<std::size_t>(k)] = {x, y};
    }
    return cmd;
  }

  double read_number(char command) {
    skip_separators();
    double value = 0;
    const char* first = d_.data() + pos_;
    const auto [ptr, ec] = std::from_chars(first, d_.data() + d_.size(), value);
    if (ec != std::errc() || !std::isfinite(value)) fail(std::string("expected a finite number for '") + command + "'");
    pos_ += static_cast<std::size_t>(ptr - first);
    return value;
  }

  void skip_separators() {
    while (pos_ < d_.size() && (std::isspace(static_cast<unsigned char>(d_[pos_])) || d_[pos_] == ',')) ++pos_;
  }

  [[noreturn]] void fail(const std::string& what) const {
    throw DataError(where_ + ": " + what + " at offset " + std::to_string(pos_) + " of the path");
  }

  const std::string& d_;
  const std::string& where_;
  std::size_t pos_ = 0;
};

Eigen::MatrixXd parse_median(const nlohmann::json& m, const std::string& where) {
  if (!m.is_array() || m.size() < 2) throw DataError(where + ": a median must be an array of at least 2 [x, y] points");
  Eigen::MatrixXd out(static_cast<Eigen::Index>(m.size()), 2);
  for (std::size_t i = 0; i < m.size(); ++i) {
    const auto& p = m[i];
    if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number())
      throw DataError(where + ", point " + std::to_string(i) + ": expected [x, y] numbers, got " + p.dump());
    out(static_cast<Eigen::Index>(i), 0) = p[0].get<double>();
    out(static_cast<Eigen::Index>(i), 1) = p[1].get<double>();
  }
  if (!out.allFinite()) throw DataError(where + ": a median point is not finite");
  return out;
}

// ---- Bézier flattening -----------------------------------------------------------------------

constexpr int kMaxDepth = 20;

template <class Emit>
void flatten_quad(const Eigen::Vector2d& p0, const Eigen::Vector2d& p1, const Eigen::Vector2d& p2, double tol,
                  int depth, Emit& emit) {
  // The curve stays within |p0 - 2 p1 + p2| / 4 of its chord.
  if (depth >= kMaxDepth || (p0 - 2 * p1 + p2).norm() / 4 <= tol) {
    emit(p2);
    return;
  }
  const Eigen::Vector2d a = (p0 + p1) / 2, b = (p1 + p2) / 2, m = (a + b) / 2;
  flatten_quad(p0, a, m, tol, depth + 1, emit);
  flatten_quad(m, b, p2, tol, depth + 1, emit);
}

template <class Emit>
void flatten_cubic(const Eigen::Vector2d& p0, const Eigen::Vector2d& p1, const Eigen::Vector2d& p2,
                   const Eigen::Vector2d& p3, double tol, int depth, Emit& emit) {
  // The curve stays within 3/4 max(|p0 - 2 p1 + p2|, |p1 - 2 p2 + p3|) of its chord.
  const double dev = 0.75 * std::max((p0 - 2 * p1 + p2).norm(), (p1 - 2 * p2 + p3).norm());
  if (depth >= kMaxDepth || dev <= tol) {
    emit(p3);
    return;
  }
  const Eigen::Vector2d a = (p0 + p1) / 2, b = (p1 + p2) / 2, c = (p2 + p3) / 2;
  const Eigen::Vector2d ab = (a + b) / 2, bc = (b + c) / 2, m = (ab + bc) / 2;
  flatten_cubic(p0, a, ab, m, tol, depth + 1, emit);
  flatten_cubic(m, bc, c, p3, tol, depth + 1, emit);
}

double point_segment_distance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

// ---- Scanline machinery shared by inside_mask() and coverage() ------------------------------

struct Edge {
  double x0, y0, y1, dxdy;  // y0 < y1; x at y is x0 + (y - y0) * dxdy
  int dir;                  // +1 when the contour runs towards +v here, -1 otherwise
};

// Non-horizontal edges of `outline`, sorted by y0.
std::vector<Edge> build_edges(const Outline& outline) {
  std::vector<Edge> edges;
  for (const Contour& c : outline.contours) {
    const Eigen::Index n = c.rows();
    for (Eigen::Index i = 0; i < n; ++i) {
      Eigen::Vector2d p = c.row(i).transpose(), q = c.row((i + 1) % n).transpose();
      if (p.y() == q.y()) continue;
      int dir = 1;
      if (p.y() > q.y()) {
        std::swap(p, q);
        dir = -1;
      }
      edges.push_back({p.x(), p.y(), q.y(), (q.x() - p.x()) / (q.y() - p.y()), dir});
    }
  }
  std::sort(edges.begin(), edges.end(), [](const Edge& a, const Edge& b) { return a.y0 < b.y0; });
  return edges;
}

// Walks scanlines in increasing y, keeping the edges that cross each one (y0 <= y < y1), and
// calls span(xa, xb) for every filled interval of the scanline under `rule`.
class ScanConverter {
 public:
  ScanConverter(const Outline& outline, FillRule rule) : edges_(build_edges(outline)), rule_(rule) {}

  template <class Span>
  void scan(double y, Span&& span) {
    while (next_ < edges_.size() && edges_[next_].y0 <= y) active_.push_back(&edges_[next_++]);
    std::erase_if(active_, [y](const Edge* e) { return e->y1 <= y; });
    crossings_.clear();
    for (const Edge* e : active_)
      if (e->y0 <= y) crossings_.emplace_back(e->x0 + (y - e->y0) * e->dxdy, e->dir);
    std::sort(crossings_.begin(), crossings_.end());
    int winding = 0;
    for (std::size_t i = 0; i + 1 < crossings_.size(); ++i) {
      winding += crossings_[i].second;
      const bool filled = rule_ == FillRule::kNonZero ? winding != 0 : (winding & 1) != 0;
      if (filled && crossings_[i + 1].first > crossings_[i].first) span(crossings_[i].first, crossings_[i + 1].first);
    }
  }

 private:
  std::vector<Edge> edges_;
  FillRule rule_;
  std::size_t next_ = 0;
  std::vector<const Edge*> active_;
  std::vector<std::pair<double, int>> crossings_;
};

// Rows [first, last) of a height-row grid that the outline's bounds touch.
std::pair<int, int> row_range(const Outline& outline, int height) {
  if (outline.contours.empty()) return {0, 0};
  const int first = std::clamp(static_cast<int>(std::floor(outline.bounds.min().y())), 0, height);
  const int last = std::clamp(static_cast<int>(std::floor(outline.bounds.max().y())) + 1, 0, height);
  return {first, last};
}

void check_size(int width, int height, const char* what) {
  if (width <= 0 || height <= 0)
    throw DataError(std::string(what) + ": image size " + std::to_string(width) + "x" + std::to_string(height) +
                    " must be positive");
}

}  // namespace

Path parse_svg_path(const std::string& d, const std::string& where) { return PathParser(d, where).parse(); }

Glyph parse_glyph(const nlohmann::json& doc, const std::string& source) {
  if (!doc.is_object()) throw DataError(source + ": a character document must be a JSON object");
  for (const char* key : {"strokes", "medians"}) {
    if (!doc.contains(key)) throw DataError(source + ": the key \"" + key + "\" is missing");
    if (!doc.at(key).is_array()) throw DataError(source + ": \"" + key + "\" must be an array");
  }
  const auto& strokes = doc.at("strokes");
  const auto& medians = doc.at("medians");
  if (strokes.empty()) throw DataError(source + ": the document has no strokes");
  if (strokes.size() != medians.size())
    throw DataError(source + ": " + std::to_string(strokes.size()) + " strokes but " + std::to_string(medians.size()) +
                    " medians");
  Glyph g;
  for (std::size_t i = 0; i < strokes.size(); ++i) {
    const std::string where = source + ": stroke " + std::to_string(i + 1);
    if (!strokes[i].is_string()) throw DataError(where + ": the outline must be an SVG path string");
    g.strokes.push_back(parse_svg_path(strokes[i].get<std::string>(), where));
    g.medians.push_back(parse_median(medians[i], where + " median"));
  }
  if (doc.contains("radStrokes")) {
    const auto& rad = doc.at("radStrokes");
    if (!rad.is_array()) throw DataError(source + ": \"radStrokes\" must be an array of stroke indices");
    for (const auto& r : rad) {
      if (!r.is_number_integer() || r.get<long long>() < 0 ||
          r.get<long long>() >= static_cast<long long>(strokes.size()))
        throw DataError(source + ": \"radStrokes\" holds " + r.dump() + ", not a stroke index below " +
                        std::to_string(strokes.size()));
      g.radical_strokes.push_back(r.get<int>());
    }
  }
  return g;
}

Glyph load_glyph(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw DataError(file.string() + ": cannot open the character document");
  std::ostringstream text;
  text << in.rdbuf();
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(text.str());
  } catch (const nlohmann::json::parse_error& e) {
    throw DataError(file.string() + ": not valid JSON (" + e.what() + ")");
  }
  return parse_glyph(doc, file.string());
}

Outline flatten(const Path& path, const EmTransform& transform, double tolerance) {
  if (!(tolerance > 0)) throw DataError("flatten: the tolerance must be > 0 pixels");
  Outline out;
  std::vector<Eigen::Vector2d> current;
  Eigen::Vector2d pen = Eigen::Vector2d::Zero(), start = pen;
  auto emit = [&](const Eigen::Vector2d& p) {
    if (current.empty() || (p - current.back()).squaredNorm() > 1e-24) current.push_back(p);
  };
  auto finish = [&] {
    if (current.size() >= 2 && (current.front() - current.back()).squaredNorm() <= 1e-24) current.pop_back();
    if (current.size() >= 3) {
      Contour c(static_cast<Eigen::Index>(current.size()), 2);
      for (std::size_t i = 0; i < current.size(); ++i) {
        c.row(static_cast<Eigen::Index>(i)) = current[i].transpose();
        out.bounds.extend(current[i]);
      }
      out.contours.push_back(std::move(c));
    }
    current.clear();
  };
  for (const PathCommand& cmd : path) {
    if (cmd.op == PathCommand::Op::kMove) {
      finish();
      pen = start = transform(cmd.points[0]);
      emit(pen);
      continue;
    }
    if (cmd.op == PathCommand::Op::kClose) {
      finish();
      pen = start;
      continue;
    }
    if (current.empty()) emit(pen);  // a drawing command right after Z starts at the subpath start
    if (cmd.op == PathCommand::Op::kLine) {
      pen = transform(cmd.points[0]);
      emit(pen);
    } else if (cmd.op == PathCommand::Op::kQuad) {
      const Eigen::Vector2d c = transform(cmd.points[0]), e = transform(cmd.points[1]);
      flatten_quad(pen, c, e, tolerance, 0, emit);
      pen = e;
    } else {
      const Eigen::Vector2d c1 = transform(cmd.points[0]), c2 = transform(cmd.points[1]), e = transform(cmd.points[2]);
      flatten_cubic(pen, c1, c2, e, tolerance, 0, emit);
      pen = e;
    }
  }
  finish();
  return out;
}

PixelGlyph to_pixels(const Glyph& glyph, int width, int height, double tolerance) {
  check_size(width, height, "to_pixels");
  const EmTransform t = EmTransform::for_image(width, height);
  PixelGlyph out;
  out.width = width;
  out.height = height;
  for (std::size_t i = 0; i < glyph.strokes.size(); ++i) {
    out.outlines.push_back(flatten(glyph.strokes[i], t, tolerance));
    const Eigen::MatrixXd& m = glyph.medians[i];
    Eigen::MatrixXd pm(m.rows(), 2);
    for (Eigen::Index r = 0; r < m.rows(); ++r) pm.row(r) = t(m.row(r).transpose()).transpose();
    out.medians.push_back(std::move(pm));
  }
  return out;
}

Eigen::MatrixXd to_sample_frame(const Eigen::MatrixXd& image_points) { return image_points.array() - 0.5; }

int winding_number(const Outline& outline, const Eigen::Vector2d& p) {
  int winding = 0;
  for (const Contour& c : outline.contours) {
    const Eigen::Index n = c.rows();
    for (Eigen::Index i = 0; i < n; ++i) {
      const Eigen::Index j = (i + 1) % n;
      const double y0 = c(i, 1), y1 = c(j, 1);
      const bool down = y0 <= p.y() && p.y() < y1, up = y1 <= p.y() && p.y() < y0;
      if (!down && !up) continue;
      const double x = c(i, 0) + (p.y() - y0) * (c(j, 0) - c(i, 0)) / (y1 - y0);
      if (x > p.x()) winding += down ? 1 : -1;
    }
  }
  return winding;
}

bool contains(const Outline& outline, const Eigen::Vector2d& p, FillRule rule) {
  if (outline.contours.empty() || !outline.bounds.contains(p)) return false;
  const int w = winding_number(outline, p);
  return rule == FillRule::kNonZero ? w != 0 : (w & 1) != 0;
}

double distance_to_outline(const Outline& outline, const Eigen::Vector2d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const Contour& c : outline.contours) {
    const Eigen::Index n = c.rows();
    for (Eigen::Index i = 0; i < n; ++i)
      best = std::min(best, point_segment_distance(p, c.row(i).transpose(), c.row((i + 1) % n).transpose()));
  }
  return best;
}

double distance_to_polyline(const Eigen::MatrixXd& polyline, const Eigen::Vector2d& p) {
  if (polyline.rows() == 0 || polyline.cols() != 2)
    throw DataError("distance_to_polyline: the polyline must be M x 2 with M >= 1");
  if (polyline.rows() == 1) return (polyline.row(0).transpose() - p).norm();
  double best = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i + 1 < polyline.rows(); ++i)
    best = std::min(best, point_segment_distance(p, polyline.row(i).transpose(), polyline.row(i + 1).transpose()));
  return best;
}

std::vector<std::uint8_t> inside_mask(const Outline& outline, int width, int height, FillRule rule) {
  check_size(width, height, "inside_mask");
  std::vector<std::uint8_t> mask(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), 0);
  ScanConverter scan(outline, rule);
  const auto [first, last] = row_range(outline, height);
  for (int row = first; row < last; ++row) {
    std::uint8_t* line = mask.data() + static_cast<std::size_t>(row) * static_cast<std::size_t>(width);
    scan.scan(row + 0.5, [&](double xa, double xb) {
      // Pixel centres col + 0.5 in [xa, xb).
      const int c0 = std::max(0, static_cast<int>(std::ceil(xa - 0.5)));
      const int c1 = std::min(width, static_cast<int>(std::ceil(xb - 0.5)));
      for (int c = c0; c < c1; ++c) line[c] = 1;
    });
  }
  return mask;
}

std::vector<float> coverage(const Outline& outline, int width, int height, const RasterOptions& options) {
  check_size(width, height, "coverage");
  if (options.subsamples < 1) throw DataError("coverage: subsamples must be >= 1");
  std::vector<float> out(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), 0.0f);
  std::vector<double> partial(static_cast<std::size_t>(width) + 1), full(static_cast<std::size_t>(width) + 1);
  ScanConverter scan(outline, options.rule);
  const double weight = 1.0 / options.subsamples;
  const auto [first, last] = row_range(outline, height);
  for (int row = first; row < last; ++row) {
    std::fill(partial.begin(), partial.end(), 0.0);
    std::fill(full.begin(), full.end(), 0.0);
    for (int k = 0; k < options.subsamples; ++k) {
      scan.scan(row + (k + 0.5) * weight, [&](double xa, double xb) {
        xa = std::clamp(xa, 0.0, static_cast<double>(width));
        xb = std::clamp(xb, 0.0, static_cast<double>(width));
        if (xb <= xa) return;
        const int ia = static_cast<int>(xa), ib = static_cast<int>(xb);
        if (ia == ib) {
          partial[static_cast<std::size_t>(ia)] += (xb - xa) * weight;
          return;
        }
        partial[static_cast<std::size_t>(ia)] += (ia + 1 - xa) * weight;
        full[static_cast<std::size_t>(ia) + 1] += weight;  // whole pixels ia+1 .. ib-1
        full[static_cast<std::size_t>(ib)] -= weight;
        partial[static_cast<std::size_t>(ib)] += (xb - ib) * weight;
      });
    }
    float* line = out.data() + static_cast<std::size_t>(row) * static_cast<std::size_t>(width);
    double run = 0;
    for (int c = 0; c < width; ++c) {
      run += full[static_cast<std::size_t>(c)];
      line[c] = static_cast<float>(std::clamp(run + partial[static_cast<std::size_t>(c)], 0.0, 1.0));
    }
  }
  return out;
}

GrayImage rasterise(const PixelGlyph& glyph, const RasterOptions& options) {
  check_size(glyph.width, glyph.height, "rasterise");
  const std::size_t n = static_cast<std::size_t>(glyph.width) * static_cast<std::size_t>(glyph.height);
  std::vector<double> alpha(n, 0.0);
  for (const Outline& outline : glyph.outlines) {
    const std::vector<float> c = coverage(outline, glyph.width, glyph.height, options);
    for (std::size_t i = 0; i < n; ++i) alpha[i] = c[i] + alpha[i] * (1.0 - c[i]);
  }
  GrayImage image{glyph.width, glyph.height, std::vector<std::uint8_t>(n)};
  for (std::size_t i = 0; i < n; ++i)
    image.pixels[i] = static_cast<std::uint8_t>(255 - std::lround(255.0 * std::clamp(alpha[i], 0.0, 1.0)));
  return image;
}

double ink_iou(const GrayImage& a, const GrayImage& b, int threshold) {
  if (a.width != b.width || a.height != b.height || a.pixels.size() != b.pixels.size())
    throw DataError("ink_iou: the images differ in size (" + std::to_string(a.width) + "x" + std::to_string(a.height) +
                    " and " + std::to_string(b.width) + "x" + std::to_string(b.height) + ")");
  std::size_t both = 0, either = 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) {
    const bool ia = a.pixels[i] < threshold, ib = b.pixels[i] < threshold;
    both += ia && ib;
    either += ia || ib;
  }
  return either == 0 ? 1.0 : static_cast<double>(both) / static_cast<double>(either);
}

}  // namespace inklearn::glyph
