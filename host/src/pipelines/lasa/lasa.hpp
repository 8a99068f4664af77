#pragma once
// Internal to the lasa pipeline (src/pipelines/lasa*.cpp): options, per-shape learning, metrics
// and figure. The flow per shape (docs/configs.md, "lasa"): mixture on (t, x, y) of every demo ->
// regressor conditioned on t at `steps` times -> movement primitive learns the regression mean
// -> reproduction and a generalisation from a shifted start.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "inklearn/core/loader.hpp"
#include "inklearn/host/config.hpp"
#include "inklearn/host/lasa_data.hpp"

namespace inklearn::host::lasa {

struct Options {
  std::filesystem::path data_dir;
  std::vector<std::string> shapes;  ///< resolved names, in run order
  bool normalise_time = true;       ///< lasa.time: "normalised" (true) or "recorded"
  int steps = 1000;
  std::optional<Eigen::Vector2d> start_offset;  ///< empty = "auto" (10% of the bounding box)
  double time_scale = 1.0;
  bool figure = true;
  int figure_width = 800;
  int figure_height = 700;
  std::uint64_t seed = 1;
};

/// Reads the options from a resolved config; finds the data folder and checks that every named
/// shape has a .mat file there. \throws DataError (missing folder; unknown shape, listing the
/// available ones; an empty folder).
Options parse_options(const LoadedConfig& config);

/// `shape` with each demo's time rescaled to start at 0 and last the demos' mean duration.
LasaShape with_normalised_time(const LasaShape& shape);

/// The plugin instances for one shape (fresh per shape: a primitive keeps what it learnt).
struct Plugins {
  std::shared_ptr<MixtureModel> mixture;
  std::shared_ptr<Regressor> regressor;
  std::shared_ptr<MovementPrimitive> primitive;
};

struct ShapeResult {
  Eigen::MatrixXd samples;  ///< the (t, x, y) rows the mixture was fitted on
  FitResult fit;
  Trajectory gmr;           ///< regression mean and covariance at the query times
  Trajectory reproduction;  ///< primitive rollout from the learnt start to the learnt goal
  Trajectory generalised;   ///< rollout from start + offset
  Eigen::Vector2d start_offset = Eigen::Vector2d::Zero();
  Eigen::VectorXd demo_mean_time;  ///< mean of the demos at equal sample index
  Eigen::MatrixXd demo_mean;
};

ShapeResult learn_shape(const LasaShape& shape, const Options& options, const Plugins& plugins, const RunContext& ctx);

/// metrics.json of one shape (docs/formats.md, "lasa metrics").
nlohmann::json shape_metrics(const LasaShape& shape, const ShapeResult& result, const Regressor& regressor);

/// figure.png of one shape: demos, regression mean with 1- and 3-sigma tubes, reproduction,
/// generalisation, start points and the goal.
void draw_shape_figure(const LasaShape& shape, const ShapeResult& result, const Options& options,
                       const std::filesystem::path& file);

}  // namespace inklearn::host::lasa
