// "Another hand": random smooth deformations of a prior with ground truth (see synth.hpp).
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include "inklearn/core/errors.hpp"
#include "inklearn/core/rng.hpp"
#include "inklearn/registration/synth.hpp"

namespace inklearn::registration {
namespace {

using Vec = Eigen::Vector2d;

double between(Rng& rng, double lo, double hi) { return lo + (hi - lo) * rng.uniform(); }

// The global and smooth parts of one deformation, drawn once per sample.
struct Deformation {
  double scale = 1;
  Eigen::Matrix2d rotation = Eigen::Matrix2d::Identity();
  Vec translation = Vec::Zero();
  std::array<Vec, 3> freq;  // cycles per em box
  std::array<Vec, 3> amp;   // em units
  std::array<double, 3> phase{};
  std::vector<Vec> shift;     // per stroke
  std::vector<double> width;  // per stroke factor

  Vec global(const Vec& p) const {
    Vec d = Vec::Zero();
    for (std::size_t k = 0; k < freq.size(); ++k) {
      d += amp[k] * std::sin(2 * std::numbers::pi * freq[k].dot(p) / glyph::kEmSize + phase[k]);
    }
    const Vec centre(glyph::kEmSize / 2, glyph::kEmTop - glyph::kEmSize / 2);
    return centre + scale * rotation * (p + d - centre) + translation;
  }
};

Deformation draw(Rng& rng, std::size_t strokes, const DeformOptions& o) {
  const double t = o.strength;
  Deformation d;
  d.scale = 1 + t * (between(rng, o.scale_min, o.scale_max) - 1);
  const double angle = t * between(rng, -o.rotation_deg, o.rotation_deg) * std::numbers::pi / 180;
  d.rotation = Eigen::Rotation2Dd(angle).toRotationMatrix();
  d.translation = t * Vec(between(rng, -o.translation, o.translation), between(rng, -o.translation, o.translation));
  double power = 0;
  for (std::size_t k = 0; k < d.freq.size(); ++k) {
    const double f = between(rng, 0.5, 1.5);
    const double dir = between(rng, 0, 2 * std::numbers::pi);
    d.freq[k] = f * Vec(std::cos(dir), std::sin(dir));
    d.amp[k] = Vec(rng.normal(), rng.normal());
    d.phase[k] = between(rng, 0, 2 * std::numbers::pi);
    power += d.amp[k].squaredNorm() / 2;  // mean of sin^2 is 1/2
  }
  for (Vec& a : d.amp) a *= t * o.field_amplitude / std::sqrt(power);
  for (std::size_t s = 0; s < strokes; ++s) {
    d.shift.push_back(t * o.stroke_shift / std::sqrt(2.0) * Vec(rng.normal(), rng.normal()));
    d.width.push_back(1 + t * between(rng, -o.width_change, o.width_change));
  }
  return d;
}

Vec nearest_on_polyline(const Eigen::MatrixXd& poly, const Vec& p) {
  Vec best = poly.row(0).transpose();
  double best_d = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 1; i < poly.rows(); ++i) {
    const Vec a = poly.row(i - 1).transpose();
    const Vec ab = poly.row(i).transpose() - a;
    const double len2 = ab.squaredNorm();
    const double f = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    const Vec q = a + f * ab;
    if ((p - q).squaredNorm() < best_d) best_d = (p - q).squaredNorm(), best = q;
  }
  return best;
}

glyph::Glyph deform(const glyph::Glyph& prior, const Deformation& d) {
  glyph::Glyph out = prior;
  for (std::size_t s = 0; s < prior.strokes.size(); ++s) {
    const Eigen::MatrixXd& median = prior.medians[s];
    for (glyph::PathCommand& cmd : out.strokes[s]) {
      for (Vec& p : cmd.points) {
        const Vec q = nearest_on_polyline(median, p);
        p = d.global(q + d.width[s] * (p - q) + d.shift[s]);
      }
    }
    for (Eigen::Index i = 0; i < median.rows(); ++i) {
      out.medians[s].row(i) = d.global(median.row(i).transpose() + d.shift[s]).transpose();
    }
  }
  return out;
}

// Ground-truth label of every ink pixel of `image` (see another_hand()).
std::vector<int> true_labels(const glyph::PixelGlyph& pg, const GrayImage& image) {
  const std::size_t area = static_cast<std::size_t>(pg.width) * pg.height;
  std::vector<std::vector<std::uint8_t>> inside;
  for (const auto& o : pg.outlines) inside.push_back(glyph::inside_mask(o, pg.width, pg.height));
  std::vector<int> labels(area, -1);
  for (std::size_t i = 0; i < area; ++i) {
    if (image.pixels[i] >= 128) continue;
    const Vec p(static_cast<double>(i % pg.width) + 0.5, static_cast<double>(i / pg.width) + 0.5);
    int covers = 0;
    for (const auto& m : inside) covers += m[i];
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t s = 0; s < inside.size(); ++s) {
      if (covers > 0 && !inside[s][i]) continue;
      const double d =
          covers > 0 ? glyph::distance_to_polyline(pg.medians[s], p) : glyph::distance_to_outline(pg.outlines[s], p);
      if (d < best) best = d, labels[i] = static_cast<int>(s);
    }
  }
  return labels;
}

}  // namespace

Sample another_hand(const glyph::Glyph& prior, std::uint64_t seed, const DeformOptions& options) {
  if (options.image_size < 16 || !(options.strength >= 0) ||
      !(options.scale_min > 0 && options.scale_min <= options.scale_max) ||
      !(options.width_change >= 0 && options.width_change < 1)) {
    throw DataError(
        "another_hand: needs image_size >= 16, strength >= 0, "
        "0 < scale_min <= scale_max and width_change in [0, 1)");
  }
  Rng rng(seed);
  const Deformation d = draw(rng, prior.strokes.size(), options);
  Sample out;
  out.deformed = deform(prior, d);
  const glyph::PixelGlyph pg = glyph::to_pixels(out.deformed, options.image_size, options.image_size);
  out.image = glyph::rasterise(pg);
  out.labels = true_labels(pg, out.image);
  out.medians = pg.medians;
  return out;
}

}  // namespace inklearn::registration
