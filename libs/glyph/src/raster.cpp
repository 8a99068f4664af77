// The scanline machinery of inside_mask() and coverage(), the anti-aliased rasteriser and the
// ink IoU of two images.
#include <algorithm>
#include <cmath>

#include "detail.hpp"
#include "inklearn/glyph/glyph.hpp"

namespace inklearn::glyph {
namespace {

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

}  // namespace

std::vector<std::uint8_t> inside_mask(const Outline& outline, int width, int height, FillRule rule) {
  detail::check_size(width, height, "inside_mask");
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
  detail::check_size(width, height, "coverage");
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
  detail::check_size(glyph.width, glyph.height, "rasterise");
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
