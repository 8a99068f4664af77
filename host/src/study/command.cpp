// `inklearn bench STUDY.json --out DIR` (see study.hpp): plan, run what is missing, summarise.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>
#include <future>
#include <iomanip>
#include <map>
#include <ostream>

#include "inklearn/core/errors.hpp"
#include "inklearn/core/json_schema.hpp"
#include "inklearn/host/results_dir.hpp"
#include "inklearn/host/study.hpp"
#include "inklearn/host/version.hpp"
#include "io/interrupt.hpp"
#include "study/figures.hpp"
#include "study/plan.hpp"
#include "study/runner.hpp"
#include "study/slurm.hpp"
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

// Written beside the study folder and renamed into it, so that the folder holds either nothing or
// the whole document: a killed study never leaves a torn one, and shards started together on one
// folder (--resume each) see it empty or complete (a folder with a study.resolved.json is a study
// folder: --resume, status and report read it).
void write_resolved(const fs::path& dir, const nlohmann::json& doc) {
  const fs::path file = dir / "study.resolved.json";
  const fs::path tmp = dir.string() + ".study.resolved.json.tmp-" + std::to_string(::getpid());
  const int slot = interrupt::remember_path(tmp);
  std::error_code ec;
  {
    std::ofstream out(tmp);
    out << doc.dump(2) << '\n';
    if (!out.flush()) {
      fs::remove(tmp, ec);
      interrupt::forget_path(slot);
      throw DataError(file.string() + ": cannot write the file (disk full?)");
    }
  }
  fs::rename(tmp, file, ec);
  interrupt::forget_path(slot);
  if (ec) {
    const std::string reason = ec.message();
    fs::remove(tmp, ec);
    throw DataError(file.string() + ": cannot write the file (" + reason + ")");
  }
}

// Prepares DIR: new (or empty) without --resume; with --resume the recorded study must match.
void prepare_out_dir(const Plan& plan, const fs::path& dir, bool resume) {
  std::error_code ec;
  const fs::path resolved = dir / "study.resolved.json";
  if (fs::exists(dir, ec) && !fs::is_empty(dir, ec)) {
    if (!resume)
      throw ConfigError(dir.string() +
                        ": the study folder already exists; pass --resume to continue it, or choose another --out");
    // Only a folder of this study is continued: anything else (a folder of the user's files)
    // would get the study written beside what it holds.
    if (fs::is_directory(dir, ec) && !fs::exists(resolved, ec))
      throw ConfigError(dir.string() +
                        ": not a study folder (no study.resolved.json) and not empty; --resume continues a folder "
                        "that `inklearn bench` wrote: choose another --out (a new or empty folder)");
    const nlohmann::json before = read_study_folder_resolved(dir);
    if (before.value("identity", nlohmann::json()) != plan.identity())
      throw ConfigError(dir.string() +
                        ": the study changed since this folder was started (items, variants, metrics, "
                        "seeds or data differ from study.resolved.json); choose another --out to run the new study");
    return;
  }
  fs::create_directories(dir, ec);
  if (ec) throw DataError(dir.string() + ": cannot create the folder (" + ec.message() + ")");
  write_resolved(dir, resolved_study(plan));
}

}  // namespace

bool is_study_file(const fs::path& file) {
  std::error_code ec;
  if (fs::is_directory(file, ec)) return false;  // read as a config, which says it is a folder
  std::ifstream in(file);
  const nlohmann::json doc = nlohmann::json::parse(in, nullptr, false);
  return !doc.is_discarded() && doc.is_object() && doc.contains("variants") && doc.contains("base");
}

namespace {
void apply_limits(const Plan& plan, const StudyOptions& options, RunnerOptions& r);
}  // namespace

void validate_study(const fs::path& file, const std::vector<fs::path>& plugin_dirs, std::ostream& out) {
  const Plan plan = make_plan(file, std::nullopt, plugin_dirs);
  RunnerOptions limits;
  apply_limits(plan, StudyOptions{}, limits);  // the study's own limits, as bench checks them
  out << file.string() << ": valid study of the " << plan.pipeline->name() << " pipeline; " << plan.items.size()
      << " items x " << plan.variants.size() << " variants x " << plan.seeds.size()
      << " seeds = " << plan.items.size() * plan.variants.size() * plan.seeds.size() << " runs; metrics";
  for (const auto& m : plan.metrics) out << " " << m.id;
  out << "\n";
}

Shard parse_shard(const std::string& spec) {
  const std::string where = "--shard " + spec + ": ";
  const std::size_t slash = spec.find('/');
  const auto number = [&](const std::string& text) {
    if (text.empty() || text.size() > 9 || text.find_first_not_of("0123456789") != std::string::npos)
      throw ConfigError(where + "expected I/N, two whole numbers with 1 <= I <= N (e.g. 3/8)");
    return static_cast<std::size_t>(std::stoul(text));
  };
  if (slash == std::string::npos) number("");
  const std::size_t i = number(spec.substr(0, slash)), n = number(spec.substr(slash + 1));
  if (n < 1) throw ConfigError(where + "the number of shards N must be at least 1");
  if (i < 1 || i > n)
    throw ConfigError(where + "the shard number I must be between 1 and N = " + std::to_string(n) +
                      " (shards are counted from 1)");
  return {i - 1, n};
}

namespace {

// The per-run limits: the study's `limits`, overridden by --run-timeout / --run-memory.
void apply_limits(const Plan& plan, const StudyOptions& options, RunnerOptions& r) {
  const nlohmann::json& limits = plan.study.at("limits");
  r.run_seconds = options.run_seconds.value_or(limits.at("run_seconds").get<double>());
  r.run_memory_mb = options.run_memory_mb.value_or(limits.at("run_memory_mb").get<std::uint64_t>());
  const std::string seconds_from =
      options.run_seconds ? "--run-timeout" : plan.study_file.string() + ": /limits/run_seconds";
  if (!std::isfinite(r.run_seconds) || r.run_seconds < 0)
    throw ConfigError(seconds_from + ": " + std::to_string(r.run_seconds) +
                      " is not a time limit: expected a finite number of seconds >= 0 (0 = no limit)");
  const std::string memory_from =
      options.run_memory_mb ? "--run-memory" : plan.study_file.string() + ": /limits/run_memory_mb";
  if (r.run_memory_mb > 0 && r.run_memory_mb < kMinRunMemoryMb)
    throw ConfigError(memory_from + ": " + std::to_string(r.run_memory_mb) +
                      " MiB is too little for any run (a worker needs about 130 MiB of address space to map the "
                      "image codecs, more to run: at 160 MiB a character of tests/data/hanzi runs, at 128 none "
                      "does); expected 0 (no limit) or at least " +
                      std::to_string(kMinRunMemoryMb) + " MiB");
  if (r.run_memory_mb > (std::uint64_t{1} << 40))
    throw ConfigError(memory_from + ": " + std::to_string(r.run_memory_mb) +
                      " MiB is beyond any address space; expected 0 (no limit) or a number of MiB up to 2^40");
}

// The study's inputs, which --out must not be or hold.
std::vector<NamedInput> study_inputs(const Plan& plan) {
  std::vector<NamedInput> inputs{{plan.study_file, "the study file"},
                                 {plan.data_dir, "the study's data folder"},
                                 {plan.images_dir, "the study's images folder"}};
  for (const Item& item : plan.items) inputs.push_back({item.file, "the file of item " + item.key});
  for (const auto& item_runs : plan.runs)
    for (const PreparedRun& run : item_runs) {
      if (!run.prepared) continue;
      for (auto& input : config_inputs(run.config)) inputs.push_back(std::move(input));
      break;  // the variants of one item share the base's files; the item's own are above
    }
  return inputs;
}

// The summary, the figures and the line that names them.
void summarise(const Plan& plan, const fs::path& dir, std::ostream& out) {
  const RunLogContents all = read_run_log(dir / "runs.jsonl");
  const Results results = arrange(plan, all.rows);
  write_summary(plan, results, dir);
  write_figures(plan, results, dir);
  out << "summary: " << (dir / "summary.md").string() << "\n";
}

// The runs of the study that DIR/runs.jsonl does not record as done.
std::size_t unrecorded_runs(const Plan& plan, const fs::path& dir) {
  const std::set<RunKey> done = completed_runs(read_run_log(dir / "runs.jsonl"));
  std::size_t missing = 0;
  for (const auto& group : study_groups(plan))
    for (const Task& t : group)
      missing += done.count(RunKey{plan.items[t.item].key, plan.variants[t.variant].name, plan.seeds[t.seed]}) == 0;
  return missing;
}

// --summary-only: DIR must hold this study with every run recorded.
void summary_only(const Plan& plan, const fs::path& dir, std::ostream& out) {
  const fs::path resolved = dir / "study.resolved.json";
  std::error_code ec;
  if (!fs::exists(resolved, ec)) throw ConfigError(dir.string() + ": no study.resolved.json: not a study folder");
  if (read_json_file(resolved.string()).value("identity", nlohmann::json()) != plan.identity())
    throw ConfigError(dir.string() + ": the folder holds another study than " + plan.study_file.string());
  const std::size_t missing = unrecorded_runs(plan, dir);
  if (missing > 0)
    throw ConfigError(dir.string() + ": " + std::to_string(missing) +
                      " runs are not recorded yet, so there is no summary; run them with --resume");
  summarise(plan, dir, out);
}

// --resume: an ok row whose run folder is gone or damaged (the summary and the figures read it)
// no longer counts as done; its row is dropped and the run runs again. \return the rows dropped.
std::size_t drop_runs_without_folder(const Plan& plan, const fs::path& dir, RunLog& log, std::ostream& err,
                                     bool quiet) {
  std::map<std::string, const Item*> items;
  for (const Item& item : plan.items) items.emplace(item.key, &item);
  std::string example;
  const std::size_t n = log.remove_rows([&](const nlohmann::json& row) {
    if (row.value("status", "") != "ok" || !row.contains("run_dir") || !row["run_dir"].is_string()) return false;
    const auto item = items.find(row.value("item", ""));
    if (item == items.end()) return false;
    try {
      (void)plan.adapter->read_report(dir / row["run_dir"].get<std::string>(), *item->second);
      return false;
    } catch (const std::exception& e) {
      if (example.empty()) example = e.what();
      return true;
    }
  });
  if (n > 0 && !quiet)
    err << "inklearn: note: --resume: " << n << " recorded runs have a missing or damaged run folder and run again ("
        << example << (n > 1 ? ", ..." : "") << ")\n";
  return n;
}

}  // namespace

void run_study(const StudyOptions& options, std::ostream& out, std::ostream& err) {
  if (options.jobs < 1) throw ConfigError("--jobs: must be at least 1");
  if (options.out.empty()) throw ConfigError("--out: the study folder must not be empty");
  if (options.retry_failed && !options.resume)
    throw ConfigError("--retry-failed: only with --resume (it runs the failed runs of an existing study folder again)");
  if (!options.slurm && !options.slurm_options_given.empty())
    throw ConfigError(options.slurm_options_given.front() +
                      ": only with --slurm (it sets how the study is submitted to Slurm); add --slurm, or leave "
                      "it out to run the study on this machine");
  RunnerOptions runner;
  runner.jobs = options.jobs;
  runner.stop_after = options.stop_after;
  runner.quiet = options.quiet;
  runner.terminal = options.terminal;
  if (!options.shard.empty()) runner.shard = parse_shard(options.shard);
  if (options.slurm && (!options.shard.empty() || options.summary_only || !options.slurm_task.empty()))
    throw ConfigError("--slurm: not with --shard, --summary-only or --slurm-task (it makes the shards itself)");
  if (!options.slurm_task.empty()) runner.only = slurm_task_runs(options.slurm_task);
  // With --slurm, the cluster is asked (scontrol, sinfo: waiting on the controller) while the
  // study is planned; a missing or unreachable Slurm is still the error reported, before anything
  // is written.
  std::future<SlurmCluster> cluster;
  if (options.slurm) cluster = std::async(std::launch::async, read_slurm_cluster, options.partition);
  const Plan plan = [&] {
    try {
      return make_plan(options.study_file, options.data, options.plugin_dirs, runner.only ? &*runner.only : nullptr);
    } catch (...) {
      if (cluster.valid()) cluster.get();  // throws first when Slurm is what is missing
      throw;
    }
  }();
  const SlurmCluster slurm_cluster = cluster.valid() ? cluster.get() : SlurmCluster{};
  apply_limits(plan, options, runner);
  const fs::path dir = fs::absolute(options.out).lexically_normal();
  refuse_output_over_inputs(dir, study_inputs(plan));
  if (options.summary_only) return summary_only(plan, dir, out);
  prepare_out_dir(plan, dir, options.resume);

  const fs::path log_file = dir / "runs.jsonl";
  RunLog log(log_file);
  if (log.dropped_torn_tail() && !options.quiet)
    err << "inklearn: note: " << log_file.string() << ": dropped a partly written last line (the study was killed)\n";
  if (options.retry_failed) {
    const std::size_t n =
        log.remove_rows([](const nlohmann::json& row) { return row.value("status", "") == "failed"; });
    if (!options.quiet) err << "inklearn: note: --retry-failed: " << n << " failed runs run again\n";
  }
  if (options.resume && options.slurm_task.empty()) drop_runs_without_folder(plan, dir, log, err, options.quiet);
  const RunLogContents before = read_run_log(log_file);
  if (options.slurm) return submit_to_slurm(options, slurm_cluster, plan, dir, completed_runs(before), out, err);
  const RunnerResult r = execute_runs(plan, dir, completed_runs(before), log, runner, err);
  out << "runs: " << r.ran << " run now (" << r.failed << " failed), " << r.skipped << " already done, of " << r.total
      << (runner.shard.count > 1 ? " in shard " + options.shard : std::string()) << " (" << std::fixed
      << std::setprecision(2) << r.seconds << " s)\n";
  if (!r.complete) {
    out << "stopped before the end: resume with `inklearn bench " << options.study_file.string() << " --out "
        << options.out.string() << " --resume`\n";
    return;
  }
  if (runner.only) {
    // The task that finds every run recorded writes the summary, so that the study is done when
    // the arrays end rather than when the summary job has been scheduled and has loaded the plan
    // (tasks ending together both write the same files, atomically).
    if (unrecorded_runs(plan, dir) == 0) {
      summarise(plan, dir, out);
      std::ofstream(summary_marker(options.slurm_task)) << "summary written by " << options.slurm_task << "\n";
    }
    out << "slurm task done\n";
    return;
  }
  if (runner.shard.count > 1) {
    out << "shard " << options.shard << " done; once every shard is, `inklearn bench merge` gives the summary\n";
    return;
  }
  summarise(plan, dir, out);
}

}  // namespace inklearn::host::study
