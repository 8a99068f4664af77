#pragma once
/// \file kinds/renderer.hpp
/// Slot "renderer": draws written strokes (trajectories with a covariance per step) onto a
/// canvas, e.g. the brush-ellipse model of method.md §7.
#include <vector>

#include "inklearn/core/plugin.hpp"
#include "inklearn/core/types.hpp"

namespace inklearn {

/// What to draw: one trajectory per stroke (T x 2 positions in pixel coordinates u = col,
/// v = row, and T 2 x 2 covariances) on a white canvas of the given size.
struct RenderRequest {
  std::vector<Trajectory> strokes;
  int width = 0;
  int height = 0;
};

class INKLEARN_CORE_EXPORT Renderer : public Plugin {
 public:
  ~Renderer() override;
  PluginKind kind() const final { return PluginKind::kRenderer; }
  /// Checks sizes (positive canvas, 2-D positions, one covariance per step, finite) first.
  GrayImage render(const RenderRequest& request) const;

 protected:
  virtual GrayImage do_render(const RenderRequest& request) const = 0;
};

}  // namespace inklearn
