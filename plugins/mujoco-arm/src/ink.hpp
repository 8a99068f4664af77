#pragma once
// The ink the brush leaves: a disc of the pressed radius at every step the tip touches the paper
// (consecutive touching steps joined by discs at most 0.5 px apart), filled on a grid `factor`
// times finer than the canvas; a pixel's gray is 255 minus 255 times its covered fraction, as the
// brush renderer does (plugins/brush), so the two images compare directly.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "inklearn/core/types.hpp"

namespace inklearn::mujoco_arm {

class Ink {
 public:
  Ink(int width, int height, int factor);
  /// The brush at canvas point `uv` (px) pressed to `radius` (px); nothing when not touching.
  void press(const Eigen::Vector2d& uv, double radius, bool touching);
  GrayImage image() const;

 private:
  void disc(const Eigen::Vector2d& uv, double radius);
  int width_, height_, factor_;
  std::vector<std::uint8_t> cells_;
  bool touching_ = false;
  Eigen::Vector2d last_uv_ = Eigen::Vector2d::Zero();
  double last_radius_ = 0.0;
};

}  // namespace inklearn::mujoco_arm
