// The "lasa" pipeline: learns LASA handwriting shapes (mixture -> regression -> movement
// primitive) and writes per-shape CSV, metrics, mixture and figure plus a summary.
#include <chrono>

#include "inklearn/core/errors.hpp"
#include "inklearn/host/csv.hpp"
#include "inklearn/host/fit.hpp"
#include "pipelines/lasa/lasa.hpp"
#include "pipelines/registry.hpp"

namespace inklearn::host {
namespace {

Eigen::MatrixXd gmr_table(const Trajectory& g) {
  Eigen::MatrixXd t(g.steps(), 6);
  for (Eigen::Index i = 0; i < g.steps(); ++i) {
    const Eigen::MatrixXd& c = g.covariance[static_cast<std::size_t>(i)];
    t.row(i) << g.time[i], g.position(i, 0), g.position(i, 1), c(0, 0), c(0, 1), c(1, 1);
  }
  return t;
}

Eigen::MatrixXd rollout_table(const Trajectory& r) {
  Eigen::MatrixXd t(r.steps(), 3);
  t << r.time, r.position;
  return t;
}

const ResolvedSlot& slot(const std::vector<ResolvedSlot>& slots, const std::string& key) {
  for (const auto& s : slots)
    if (s.key == key) return s;
  throw ConfigError("/" + key + ": slot not resolved");
}

nlohmann::json headline(const nlohmann::json& m, double seconds) {
  return {{"shape", m["shape"]},
          {"components", m["mixture"]["components"]},
          {"gmr_rmse_to_demo_mean", m["gmr"]["to_demo_mean"]["rmse"]},
          {"gmr_dtw_mean_to_demo_mean", m["gmr"]["to_demo_mean"]["dtw_mean"]},
          {"gmr_rmse_to_demos_average", m["gmr"]["to_demos_average"]["rmse"]},
          {"tube_3sigma_fraction", m["gmr"]["tube_3sigma_fraction"]},
          {"dmp_rmse_to_demo_mean", m["dmp_reproduction"]["to_demo_mean"]["rmse"]},
          {"dmp_rmse_to_gmr", m["dmp_reproduction"]["to_gmr"]["rmse"]},
          {"dmp_generalised_goal_error", m["dmp_generalised"]["goal_error"]},
          {"seconds", seconds}};
}

class LasaPipeline final : public Pipeline {
 public:
  std::string name() const override { return "lasa"; }
  std::vector<SlotSpec> slots() const override {
    return {{"mixture", PluginKind::kMixtureModel},
            {"regressor", PluginKind::kRegressor},
            {"primitive", PluginKind::kMovementPrimitive}};
  }

  void run(const RunRequest& req) const override {
    const auto run_start = std::chrono::steady_clock::now();
    const lasa::Options options = lasa::parse_options(req.config);
    const ResolvedSlot& mix = slot(req.slots, "mixture");
    const ResolvedSlot& reg = slot(req.slots, "regressor");
    const ResolvedSlot& prim = slot(req.slots, "primitive");
    // Read (and so check) every shape before any learning: bad data fails fast.
    std::vector<LasaShape> shapes;
    for (const auto& name : options.shapes) {
      LasaShape shape = read_lasa_shape(options.data_dir / (name + ".mat"));
      shapes.push_back(options.normalise_time ? lasa::with_normalised_time(shape) : std::move(shape));
    }

    nlohmann::json summary_shapes = nlohmann::json::array();
    const RunContext ctx{options.seed, &req.progress};
    for (std::size_t i = 0; i < shapes.size(); ++i) {
      const LasaShape& shape = shapes[i];
      const auto start = std::chrono::steady_clock::now();
      req.progress.report("lasa", static_cast<double>(i) / static_cast<double>(shapes.size()),
                          shape.name + " (" + std::to_string(i + 1) + "/" + std::to_string(shapes.size()) + ")");
      lasa::Plugins plugins{
          req.registry.create_as<MixtureModel>(mix.plugin_id, mix.params, "/mixture/params"),
          req.registry.create_as<Regressor>(reg.plugin_id, reg.params, "/regressor/params"),
          req.registry.create_as<MovementPrimitive>(prim.plugin_id, prim.params, "/primitive/params")};
      const lasa::ShapeResult r = lasa::learn_shape(shape, options, plugins, ctx);
      nlohmann::json metrics = lasa::shape_metrics(shape, r, *plugins.regressor);

      const std::string dir = shape.name + "/";
      write_csv(req.out.file(dir + "gmr.csv"), {"t", "x", "y", "cov_xx", "cov_xy", "cov_yy"}, gmr_table(r.gmr));
      write_csv(req.out.file(dir + "dmp_reproduction.csv"), {"t", "x", "y"}, rollout_table(r.reproduction));
      write_csv(req.out.file(dir + "dmp_generalised.csv"), {"t", "x", "y"}, rollout_table(r.generalised));
      req.out.write_json(dir + "mixture.json", fit_result_document(r.fit, *plugins.mixture, mix.params, options.seed,
                                                                   r.samples, shape.file.string() + " (t, x, y)"));
      req.out.write_json(dir + "metrics.json", metrics);
      if (options.figure) lasa::draw_shape_figure(shape, r, options, req.out.file(dir + "figure.png"));
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      summary_shapes.push_back(headline(metrics, seconds));
      req.progress.report("lasa", static_cast<double>(i + 1) / static_cast<double>(shapes.size()),
                          shape.name + ": GMR RMSE to demo mean " +
                              format_number(metrics["gmr"]["to_demo_mean"]["rmse"].get<double>()) + ", 3-sigma tube " +
                              format_number(metrics["gmr"]["tube_3sigma_fraction"].get<double>()));
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - run_start).count();
    req.out.write_json("summary.json", {{"format", "inklearn.lasa-summary"},
                                        {"format_version", 1},
                                        {"name", req.config.resolved.at("name")},
                                        {"pipeline", "lasa"},
                                        {"data_dir", options.data_dir.string()},
                                        {"shapes", summary_shapes},
                                        {"seconds", seconds}});
  }
};

}  // namespace

std::unique_ptr<Pipeline> make_lasa_pipeline() { return std::make_unique<LasaPipeline>(); }

}  // namespace inklearn::host
