#include "inklearn/host/fit.hpp"

#include "inklearn/core/errors.hpp"
#include "inklearn/host/csv.hpp"
#include "inklearn/host/plot_mixture.hpp"
#include "inklearn/host/results_dir.hpp"
#include "inklearn/host/version.hpp"

namespace inklearn::host {
namespace {

// components.png (2-D points) and em_trace.png into `out`; what was written or left out into `run`.
void write_fit_figures(const FitResult& fit, const MixtureModel& plugin, const Eigen::MatrixXd& samples,
                       const ResultsDir& out, FitRun& run) {
  const std::string who = plugin.label() + ": ", k = std::to_string(fit.mixture.size());
  if (samples.cols() == 2) {
    int curved = 0;
    for (const auto& c : fit.mixture.components()) curved += c.type == AxisType::kCurved;
    plot::Figure fig(800, 700);
    fig.set_title(who + k + " components (" + std::to_string(curved) + " curved), 1 and 3 sigma across each axis");
    fig.set_labels("x (column 1)", "y (column 2)");
    fig.set_equal_aspect(true);
    plot::add_mixture(fig, fit.mixture, samples, fit.axes, 0, samples.rows() <= 2000 ? 2.5 : 1.2);
    plot::add_mixture_legend(fig);
    fig.save_png(out.file("components.png"));
    run.figures.push_back("components.png");
  } else {
    run.notes.push_back("components.png left out: the points are " + std::to_string(samples.cols()) +
                        "-D, the components figure needs 2-D points");
  }
  plot::Figure trace =
      plot::trace_figure({plot::fit_trace(fit, samples.rows(),
                                          "K = " + k + ", " + std::to_string(fit.log_likelihood_trace.size()) +
                                              " iterations" + (fit.converged ? ", converged" : ""))},
                         800, 500);
  trace.set_title(who + "log-likelihood per iteration (" + std::to_string(samples.rows()) + " points)");
  trace.save_png(out.file("em_trace.png"));
  run.figures.push_back("em_trace.png");
}

}  // namespace

nlohmann::json fit_result_document(const FitResult& fit, const MixtureModel& plugin, const nlohmann::json& params,
                                   std::uint64_t seed, const Eigen::MatrixXd& samples, const std::string& source) {
  const PluginDescriptor* d = plugin.descriptor();
  const double log_likelihood = fit.mixture.log_likelihood(samples);
  return {{"format", "inklearn.fit-result"},
          {"format_version", 1},
          {"plugin", {{"id", d->id}, {"kind", kind_name(d->kind)}, {"version", d->version}}},
          {"params", params},
          {"seed", seed},
          {"data", {{"source", source}, {"samples", samples.rows()}, {"dim", samples.cols()}}},
          {"mixture", fit.mixture.to_json()},
          {"log_likelihood", log_likelihood},
          {"mean_log_likelihood", log_likelihood / static_cast<double>(samples.rows())},
          {"bic", fit.mixture.bic(samples)},
          {"log_likelihood_trace", fit.log_likelihood_trace},
          {"iterations", fit.iterations},
          {"converged", fit.converged},
          {"seconds", fit.seconds},
          {"details", fit.details},
          {"host", {{"program", "inklearn"}, {"version", version()}, {"git_revision", git_revision()}}}};
}

FitRun run_fit(const FitOptions& options, const PluginRegistry& registry, ProgressSink& progress) {
  refuse_output_over_inputs(options.out, {{options.data, "the --data file"}});
  ResultsDir out(options.out, options.force);  // refuses an existing --out before any work
  const Eigen::MatrixXd samples = read_points_csv(options.data);
  if (!registry.contains(options.plugin_id)) {
    std::string known;
    for (const auto& p : registry.plugins())
      if (p.descriptor->kind == PluginKind::kMixtureModel)
        known += std::string(known.empty() ? " " : ", ") + p.descriptor->id;
    std::string rejected;  // a file that failed to load may be the plugin meant
    for (const auto& r : registry.rejected()) rejected += "\n  " + r.path + ": " + r.reason;
    throw ConfigError("--plugin: unknown plugin '" + options.plugin_id +
                      "'; loaded mixture-model plugins:" + (known.empty() ? " none (see `inklearn plugins`)" : known) +
                      (rejected.empty() ? "" : "; rejected files:" + rejected));
  }
  const PluginDescriptor& d = *registry.get(options.plugin_id).descriptor;
  if (d.kind != PluginKind::kMixtureModel)
    throw ConfigError("--plugin: plugin '" + options.plugin_id + "' is a " + kind_name(d.kind) +
                      " plugin; fit needs a " + kind_name(PluginKind::kMixtureModel) + " plugin");
  const auto plugin = registry.create_as<MixtureModel>(options.plugin_id, options.params, "--param");
  const ParamTable table{plugin->descriptor()->params, plugin->descriptor()->n_params};
  const nlohmann::json params = Params::resolve(table, options.params, "--param").json();
  progress.report("fit", 0.0,
                  plugin->label() + " on " + std::to_string(samples.rows()) + " x " + std::to_string(samples.cols()) +
                      " points from " + options.data.string());
  const RunContext ctx{options.seed, &progress};
  const FitResult fit = plugin->fit(samples, ctx);
  FitRun run;
  run.document = fit_result_document(fit, *plugin, params, options.seed, samples,
                                     std::filesystem::absolute(options.data).lexically_normal().string());
  out.write_json("mixture.json", run.document);
  if (options.figures) write_fit_figures(fit, *plugin, samples, out, run);
  out.commit();
  progress.report("fit", 1.0,
                  std::to_string(fit.mixture.size()) + " components, " + std::to_string(fit.iterations) +
                      " iterations, logL " + std::to_string(run.document["log_likelihood"].get<double>()));
  return run;
}

}  // namespace inklearn::host
