// `inklearn bench STUDY.json --out DIR` (see study.hpp): plan, run what is missing, summarise.
#include <chrono>
#include <ctime>
#include <fstream>
#include <iomanip>
#include <ostream>

#include "inklearn/core/errors.hpp"
#include "inklearn/core/json_schema.hpp"
#include "inklearn/host/study.hpp"
#include "inklearn/host/version.hpp"
#include "study/figures.hpp"
#include "study/plan.hpp"
#include "study/runner.hpp"
#include "study/summary.hpp"

namespace inklearn::host::study {
namespace {

namespace fs = std::filesystem;

std::string utc_now() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char stamp[32];
  std::strftime(stamp, sizeof(stamp), "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return stamp;
}

// study.resolved.json: the study with defaults, what it expands to (items, each variant's
// config and plugins with ids and versions, metrics), and the host that ran it.
nlohmann::json resolved_study(const Plan& plan) {
  nlohmann::json items = nlohmann::json::array(), variants = nlohmann::json::array(), metrics = nlohmann::json::array();
  for (const auto& i : plan.items) items.push_back({{"key", i.key}, {"label", i.label}, {"file", i.file.string()}});
  for (std::size_t v = 0; v < plan.variants.size(); ++v) {
    const PreparedRun& run = plan.runs.front()[v];
    nlohmann::json doc = resolved_config_document(run.config, run.slots);
    variants.push_back({{"name", plan.variants[v].name},
                        {"description", plan.variants[v].description},
                        {"config", doc["config"]},
                        {"plugins", doc["plugins"]}});
  }
  for (const auto& m : plan.metrics)
    metrics.push_back({{"id", m.id},
                       {"name", m.name},
                       {"better", m.direction == MetricDirection::kHigherIsBetter ? "higher" : "lower"},
                       {"source", m.plugin ? "plugin" : "pipeline"},
                       {"version", m.version},
                       {"params", m.params}});
  return {{"format", "inklearn.study-resolved"},
          {"format_version", 1},
          {"study_file", plan.study_file.string()},
          {"name", plan.name},
          {"study", plan.study},
          {"pipeline", plan.pipeline->name()},
          {"data_dir", plan.data_dir.string()},
          {"items", items},
          {"variants", variants},
          {"metrics", metrics},
          {"seeds", plan.seeds},
          {"identity", plan.identity()},
          {"host", {{"program", "inklearn"}, {"version", version()}, {"git_revision", git_revision()}}},
          {"created_utc", utc_now()}};
}

void write_json(const fs::path& file, const nlohmann::json& doc) {
  std::ofstream out(file);
  out << doc.dump(2) << '\n';
  if (!out.flush()) throw DataError(file.string() + ": cannot write the file (disk full?)");
}

// Prepares DIR: new (or empty) without --resume; with --resume the recorded study must match.
void prepare_out_dir(const Plan& plan, const fs::path& dir, bool resume) {
  std::error_code ec;
  const fs::path resolved = dir / "study.resolved.json";
  if (fs::exists(dir, ec) && !fs::is_empty(dir, ec)) {
    if (!resume)
      throw ConfigError(dir.string() +
                        ": the study folder already exists; pass --resume to continue it, or choose another --out");
    if (fs::exists(resolved, ec)) {
      const nlohmann::json before = read_json_file(resolved.string());
      if (before.value("identity", nlohmann::json()) != plan.identity())
        throw ConfigError(dir.string() +
                          ": the study changed since this folder was started (items, variants, metrics, "
                          "seeds or data differ from study.resolved.json); choose another --out to run the new study");
      return;
    }
  }
  fs::create_directories(dir, ec);
  if (ec) throw DataError(dir.string() + ": cannot create the folder (" + ec.message() + ")");
  write_json(resolved, resolved_study(plan));
}

}  // namespace

bool is_study_file(const fs::path& file) {
  std::ifstream in(file);
  const nlohmann::json doc = nlohmann::json::parse(in, nullptr, false);
  return !doc.is_discarded() && doc.is_object() && doc.contains("variants") && doc.contains("base");
}

void validate_study(const fs::path& file, const std::vector<fs::path>& plugin_dirs, std::ostream& out) {
  const Plan plan = make_plan(file, std::nullopt, plugin_dirs);
  out << file.string() << ": valid study of the " << plan.pipeline->name() << " pipeline; " << plan.items.size()
      << " items x " << plan.variants.size() << " variants x " << plan.seeds.size()
      << " seeds = " << plan.items.size() * plan.variants.size() * plan.seeds.size() << " runs; metrics";
  for (const auto& m : plan.metrics) out << " " << m.id;
  out << "\n";
}

void run_study(const StudyOptions& options, std::ostream& out, std::ostream& err) {
  if (options.jobs < 1) throw ConfigError("--jobs: must be at least 1");
  if (options.out.empty()) throw ConfigError("--out: the study folder must not be empty");
  const Plan plan = make_plan(options.study_file, options.data, options.plugin_dirs);
  const fs::path dir = fs::absolute(options.out).lexically_normal();
  prepare_out_dir(plan, dir, options.resume);

  const fs::path log_file = dir / "runs.jsonl";
  const RunLogContents before = read_run_log(log_file);
  if (before.partial_tail && !options.quiet)
    err << "inklearn: note: " << log_file.string() << ": dropped a partly written last line (the study was killed)\n";
  RunLog log(log_file, before.valid_bytes);
  const RunnerResult r =
      execute_runs(plan, dir, completed_runs(before), log,
                   RunnerOptions{options.jobs, options.stop_after, options.quiet, options.terminal}, err);
  out << "runs: " << r.ran << " run now (" << r.failed << " failed), " << r.skipped << " already done, of " << r.total
      << " (" << std::fixed << std::setprecision(2) << r.seconds << " s)\n";
  if (!r.complete) {
    out << "stopped before the end: resume with `inklearn bench " << options.study_file.string() << " --out "
        << options.out.string() << " --resume`\n";
    return;
  }
  const RunLogContents all = read_run_log(log_file);
  const Results results = arrange(plan, all.rows);
  write_summary(plan, results, dir);
  write_figures(plan, results, dir);
  out << "summary: " << (dir / "summary.md").string() << "\n";
}

}  // namespace inklearn::host::study
