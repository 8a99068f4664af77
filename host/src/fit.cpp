#include "inklearn/host/fit.hpp"

#include "inklearn/core/errors.hpp"
#include "inklearn/host/csv.hpp"
#include "inklearn/host/results_dir.hpp"
#include "inklearn/host/version.hpp"

namespace inklearn::host {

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

nlohmann::json run_fit(const FitOptions& options, const PluginRegistry& registry, ProgressSink& progress) {
  ResultsDir out(options.out, options.force);  // refuses an existing --out before any work
  const Eigen::MatrixXd samples = read_points_csv(options.data);
  if (!registry.contains(options.plugin_id)) {
    std::string known;
    for (const auto& p : registry.plugins())
      if (p.descriptor->kind == PluginKind::kMixtureModel) known += std::string(known.empty() ? " " : ", ") + p.descriptor->id;
    throw ConfigError("--plugin: unknown plugin '" + options.plugin_id + "'; loaded mixture-model plugins:" +
                      (known.empty() ? " none (see `inklearn plugins`)" : known));
  }
  const auto plugin = registry.create_as<MixtureModel>(options.plugin_id, options.params, "--param");
  const ParamTable table{plugin->descriptor()->params, plugin->descriptor()->n_params};
  const nlohmann::json params = Params::resolve(table, options.params, "--param").json();
  progress.report("fit", 0.0, plugin->label() + " on " + std::to_string(samples.rows()) + " x " +
                                  std::to_string(samples.cols()) + " points from " + options.data.string());
  const RunContext ctx{options.seed, &progress};
  const FitResult fit = plugin->fit(samples, ctx);
  nlohmann::json doc = fit_result_document(fit, *plugin, params, options.seed, samples,
                                           std::filesystem::absolute(options.data).lexically_normal().string());
  out.write_json("mixture.json", doc);
  out.commit();
  progress.report("fit", 1.0, std::to_string(fit.mixture.size()) + " components, " + std::to_string(fit.iterations) +
                                  " iterations, logL " + std::to_string(doc["log_likelihood"].get<double>()));
  return doc;
}

}  // namespace inklearn::host
