#pragma once
/// \file kinds/executor.hpp
/// Slot "executor": executes learnt writing trajectories on a (simulated) robot holding a brush
/// over a sheet of paper, and reports what was executed and what the brush left on the paper.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "inklearn/core/plugin.hpp"
#include "inklearn/core/progress.hpp"
#include "inklearn/core/types.hpp"

namespace inklearn {

/// Where the canvas lies in the robot's world (metres, z up, the table surface is z = 0 under the
/// paper). Canvas pixel (col, row) has its centre at (u, v) = (col, row) and the canvas spans
/// u in [-1/2, width - 1/2]: the point (u, v) maps to
///   centre + s (u - (width - 1) / 2) a + s (v - (height - 1) / 2) b,  s = paper_width / width,
/// with a = (cos yaw, sin yaw, 0) and b = (sin yaw, -cos yaw, 0) (seen from above the image is not
/// mirrored).
struct PaperPlacement {
  Eigen::Vector2d centre = Eigen::Vector2d(0.45, 0.0);  ///< paper centre in the world, m
  double width = 0.12;                                  ///< paper width along a (canvas width), m
  double yaw = 0.0;                                     ///< rad
};

/// What to execute: one trajectory per stroke in canvas pixels (T x 2 positions, T time stamps,
/// T 2 x 2 covariances = the brush of the renderer, drawn with the ellipse factor `brush_scale`)
/// on a canvas of width x height px placed by `paper`. Time is in trajectory units; one unit
/// lasts `seconds_per_unit` seconds at the learnt speed.
struct ExecutionRequest {
  std::vector<Trajectory> strokes;
  int width = 0;
  int height = 0;
  PaperPlacement paper;
  double seconds_per_unit = 0.01;
  double brush_scale = 3.0;
};

/// What happened during one stroke (from its first pressed step to its last).
struct ExecutedStroke {
  Eigen::Index first = 0;         ///< first step of the stroke in the execution timeline
  Eigen::Index last = 0;          ///< last step (inclusive)
  double time_scale = 1.0;        ///< >= 1: how much slower than learnt the stroke was executed
  double tracking_rmse = 0.0;     ///< m: RMS distance of the tip from the (time-scaled) target in the paper plane
  double tracking_max = 0.0;      ///< m: largest such distance
  double contact_fraction = 0.0;  ///< share of the stroke's steps with the brush touching the paper
  double seconds = 0.0;           ///< simulated duration of the stroke, s
  std::string note;               ///< e.g. why it was slowed down; empty when nothing to say
};

/// Everything executed, step by step (N steps of `dt` seconds, J joints).
struct ExecutionResult {
  double dt = 0.0;
  Eigen::VectorXd time;                  ///< N, s
  Eigen::MatrixXd tip;                   ///< N x 7: tip position (x, y, z, m) and orientation (w, x, y, z)
  Eigen::MatrixXd tip_canvas;            ///< N x 2: tip position on the canvas, px (u, v)
  Eigen::MatrixXd target_canvas;         ///< N x 2: the commanded tip position on the canvas, px
  Eigen::VectorXd pressure;              ///< N: normal force of the brush on the paper, N
  Eigen::VectorXd width;                 ///< N: pressed brush width, px (0 without contact)
  Eigen::VectorXi contact;               ///< N: 1 when the brush touches the paper
  Eigen::VectorXi stroke;                ///< N: the stroke being written (0-based), -1 between strokes
  Eigen::MatrixXd joint_position;        ///< N x J, rad
  Eigen::MatrixXd joint_velocity;        ///< N x J, rad/s
  std::vector<std::string> joint_names;  ///< J
  Eigen::MatrixXd joint_limits;          ///< J x 2: lower, upper, rad
  Eigen::VectorXd velocity_limits;       ///< J: rad/s
  std::vector<ExecutedStroke> strokes;   ///< one per requested stroke
  GrayImage written;                     ///< the ink on the canvas (from the contacts)
  /// The brush's press test, one row per commanded depth: depth (m), compression (m), normal
  /// force (N), pressed width (px); empty for an executor without one.
  Eigen::MatrixXd calibration;
  double cpu_seconds = 0.0;  ///< CPU time of the execution (physics + control)
  std::vector<std::string> notes;

  Eigen::Index steps() const { return time.size(); }
};

class INKLEARN_CORE_EXPORT Executor : public Plugin {
 public:
  ~Executor() override;
  PluginKind kind() const final { return PluginKind::kExecutor; }
  /// Checks the request (positive canvas and paper, at least one stroke, >= 2 steps per stroke,
  /// increasing time, one 2 x 2 covariance per step, finite values, every point on the canvas)
  /// and the result (consistent sizes, finite values, an image of the canvas size).
  /// \throws DataError for a trajectory off the paper or a placement the robot cannot reach.
  ExecutionResult execute(const ExecutionRequest& request, const RunContext& ctx) const;

 protected:
  virtual ExecutionResult do_execute(const ExecutionRequest& request, const RunContext& ctx) const = 0;
};

}  // namespace inklearn
