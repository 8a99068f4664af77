#include "ink.hpp"

#include <algorithm>
#include <cmath>

namespace inklearn::mujoco_arm {

Ink::Ink(int width, int height, int factor)
    : width_(width),
      height_(height),
      factor_(factor),
      cells_(static_cast<std::size_t>(width) * height * factor * factor, 0) {}

void Ink::press(const Eigen::Vector2d& uv, double radius, bool touching) {
  if (!touching) {
    touching_ = false;
    return;
  }
  if (touching_) {
    const int pieces = static_cast<int>(std::ceil((uv - last_uv_).norm() / 0.5));
    for (int i = 1; i < std::min(pieces, 100000); ++i) {
      const double w = static_cast<double>(i) / pieces;
      disc(last_uv_ + w * (uv - last_uv_), last_radius_ + w * (radius - last_radius_));
    }
  }
  disc(uv, radius);
  touching_ = true;
  last_uv_ = uv;
  last_radius_ = radius;
}

// Subsample (i, j) of pixel (col, row) sits at (col - 1/2 + (i + 1/2) / f, row - 1/2 + (j + 1/2) / f).
void Ink::disc(const Eigen::Vector2d& uv, double radius) {
  const double f = factor_;
  const int cols = width_ * factor_, rows = height_ * factor_;
  const int r_lo = std::max(0, static_cast<int>(std::ceil((uv.y() - radius + 0.5) * f - 0.5)));
  const int r_hi = std::min(rows - 1, static_cast<int>(std::floor((uv.y() + radius + 0.5) * f - 0.5)));
  for (int r = r_lo; r <= r_hi; ++r) {
    const double dy = (r + 0.5) / f - 0.5 - uv.y();
    const double half2 = radius * radius - dy * dy;
    if (half2 < 0) continue;
    const double half = std::sqrt(half2);
    const int c_lo = std::max(0, static_cast<int>(std::ceil((uv.x() - half + 0.5) * f - 0.5)));
    const int c_hi = std::min(cols - 1, static_cast<int>(std::floor((uv.x() + half + 0.5) * f - 0.5)));
    if (c_lo <= c_hi)
      std::fill(cells_.begin() + static_cast<std::ptrdiff_t>(r) * cols + c_lo,
                cells_.begin() + static_cast<std::ptrdiff_t>(r) * cols + c_hi + 1, std::uint8_t{1});
  }
}

GrayImage Ink::image() const {
  GrayImage img;
  img.width = width_;
  img.height = height_;
  img.pixels.assign(static_cast<std::size_t>(width_) * height_, 255);
  const int cols = width_ * factor_, per_pixel = factor_ * factor_;
  for (int row = 0; row < height_; ++row)
    for (int col = 0; col < width_; ++col) {
      int n = 0;
      for (int j = 0; j < factor_; ++j)
        for (int i = 0; i < factor_; ++i)
          n += cells_[static_cast<std::size_t>(row * factor_ + j) * cols + col * factor_ + i];
      img.pixels[static_cast<std::size_t>(row) * width_ + col] =
          static_cast<std::uint8_t>(255 - (255 * n + per_pixel / 2) / per_pixel);
    }
  return img;
}

}  // namespace inklearn::mujoco_arm
