// Parallel execution of a study's runs (see runner.hpp).
#include "study/runner.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <map>
#include <mutex>
#include <optional>
#include <ostream>
#include <thread>
#include <tuple>

#include "inklearn/core/errors.hpp"
#include "inklearn/host/compare.hpp"
#include "inklearn/host/results_dir.hpp"
#include "io/image.hpp"

namespace inklearn::host::study {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

class SilentProgress final : public ProgressSink {
 public:
  void report(std::string_view, double, std::string_view) override {}
};

std::string one_line(std::string text) {
  for (char& c : text)
    if (c == '\n') c = ' ';
  return text;
}

struct Task {
  std::size_t item, variant, seed;
};

// The tasks to run, in groups a worker runs one after another on one FitCache: tasks of one item
// and seed whose configs give the same fit-sharing key; a task without a key is a group of one.
std::vector<std::vector<Task>> group_tasks(const Plan& plan, const std::vector<Task>& tasks) {
  std::vector<std::vector<Task>> groups;
  std::map<std::tuple<std::size_t, std::size_t, std::string>, std::size_t> index;
  for (const Task& t : tasks) {
    const std::string key = plan.adapter->fit_sharing_key(plan.runs[t.item][t.variant].config.resolved);
    if (key.empty()) {
      groups.push_back({t});
      continue;
    }
    const auto [it, added] = index.try_emplace({t.item, t.seed, key}, groups.size());
    if (added) groups.emplace_back();
    groups[it->second].push_back(t);
  }
  return groups;
}

// What a worker thread keeps across its runs: one instance of every metric plugin.
struct Worker {
  std::vector<std::shared_ptr<Metric>> metrics;  // parallel to plan.metrics (null: reported metric)
  explicit Worker(const Plan& plan) {
    for (const auto& m : plan.metrics)
      metrics.push_back(m.plugin ? plan.registry->create_as<Metric>(m.id, m.params, "/metric_params/" + m.id)
                                 : nullptr);
  }
};

// The metric values of a finished run: reported ones from its report, plugin ones on its images.
void measure(const Plan& plan, Worker& worker, const RunReport& report, nlohmann::json& values,
             nlohmann::json& unavailable) {
  std::optional<LoadedImage> demo, result;
  for (std::size_t k = 0; k < plan.metrics.size(); ++k) {
    const MetricSpec& m = plan.metrics[k];
    double value = std::nan("");
    std::string reason;
    const auto reported = report.metrics.find(m.id);
    const auto missing = report.unavailable.find(m.id);
    if (missing != report.unavailable.end()) {
      reason = missing->second;
    } else if (reported != report.metrics.end()) {
      value = reported->second;
    } else if (m.plugin && report.images_comparable) {
      if (!demo) demo = load_gray_image(report.demonstration);
      if (!result) result = load_gray_image(report.result);
      const MetricValue v = worker.metrics[k]->evaluate(demo->image, result->image);
      value = v.available ? v.value : std::nan("");
      reason = v.reason;
    } else {
      reason = "the run reported no value";
    }
    if (std::isnan(value) && reason.empty()) reason = "the run reported no value";
    values[m.id] = metric_value_json(value, !std::isnan(value));
    if (!reason.empty()) unavailable[m.id] = reason;
  }
}

// Removes what a killed earlier attempt at this run left: ResultsDir's "<folder>.tmp-XXXXXX".
void remove_leftovers(const fs::path& folder) {
  std::error_code ec;
  const std::string prefix = folder.filename().string() + ".tmp-";
  for (const auto& e : fs::directory_iterator(folder.parent_path(), ec))
    if (e.path().filename().string().rfind(prefix, 0) == 0) fs::remove_all(e.path(), ec);
}

nlohmann::json run_one(const Plan& plan, Worker& worker, FitCache& fits, const Task& t, const fs::path& out_dir) {
  const auto start = Clock::now();
  const Item& item = plan.items[t.item];
  const Variant& variant = plan.variants[t.variant];
  const std::uint64_t seed = plan.seeds[t.seed];
  const fs::path folder = run_folder(item, variant, seed);
  nlohmann::json row = {{"item", item.key},
                        {"label", item.label},
                        {"variant", variant.name},
                        {"seed", seed},
                        {"run_dir", folder.string()}};
  nlohmann::json values = nlohmann::json::object(), unavailable = nlohmann::json::object(),
                 stages = nlohmann::json::object();
  try {
    const PreparedRun& prepared = plan.runs[t.item][t.variant];
    LoadedConfig config = prepared.config;
    config.document["seed"] = seed;
    config.resolved["seed"] = seed;
    const auto run_start = Clock::now();
    {
      remove_leftovers(out_dir / folder);
      ResultsDir results(out_dir / folder, true);
      results.write_json("config.resolved.json", resolved_config_document(config, prepared.slots));
      SilentProgress silent;
      plan.pipeline->run(RunRequest{config, prepared.slots, *plan.registry, results, silent, &fits});
      results.commit();
    }
    stages["run"] = since(run_start);
    const RunReport report = plan.adapter->read_report(out_dir / folder, item);
    for (const auto& [stage, seconds] : report.stages) stages[stage] = seconds;
    const auto metrics_start = Clock::now();
    measure(plan, worker, report, values, unavailable);
    stages["study_metrics"] = since(metrics_start);
    row["status"] = "ok";
  } catch (const std::exception& e) {
    row["status"] = "failed";
    row["error"] = one_line(e.what());
    for (const auto& m : plan.metrics) values[m.id] = nullptr;
  }
  row["metrics"] = values;
  row["unavailable"] = unavailable;
  row["stages"] = stages;
  row["seconds"] = since(start);
  return row;
}

// Progress on stderr: a bar redrawn in place on a terminal, else one line per finished run.
class Progress {
 public:
  Progress(std::ostream& out, const RunnerOptions& o, std::size_t todo) : out_(out), options_(o), todo_(todo) {}
  void done(const nlohmann::json& row) {
    if (options_.quiet) return;
    const std::lock_guard<std::mutex> lock(mutex_);
    ++done_;
    failed_ += row["status"] == "failed" ? 1 : 0;
    const double elapsed = since(start_);
    if (options_.terminal) {
      constexpr int kWidth = 30;
      const int filled = static_cast<int>(kWidth * done_ / std::max<std::size_t>(todo_, 1));
      const double eta = done_ > 0 ? elapsed / static_cast<double>(done_) * static_cast<double>(todo_ - done_) : 0.0;
      out_ << "\r[" << std::string(static_cast<std::size_t>(filled), '#')
           << std::string(static_cast<std::size_t>(kWidth - filled), '.') << "] " << done_ << "/" << todo_
           << "  failed " << failed_ << "  " << std::lround(elapsed) << " s, eta " << std::lround(eta) << " s   "
           << std::flush;
      if (done_ == todo_) out_ << "\n";
      return;
    }
    out_ << "[bench] " << done_ << "/" << todo_ << " " << row["label"].get<std::string>() << " "
         << row["variant"].get<std::string>() << " seed " << row["seed"] << ": " << row["status"].get<std::string>();
    if (row.contains("error")) out_ << ": " << row["error"].get<std::string>();
    out_ << " (" << std::lround(row["seconds"].get<double>() * 1000.0) << " ms)" << std::endl;
  }

 private:
  std::ostream& out_;
  RunnerOptions options_;
  std::size_t todo_, done_ = 0, failed_ = 0;
  Clock::time_point start_ = Clock::now();
  std::mutex mutex_;
};

}  // namespace

fs::path run_folder(const Item& item, const Variant& variant, std::uint64_t seed) {
  return fs::path("runs") / item.key / variant.name / ("seed-" + std::to_string(seed));
}

RunnerResult execute_runs(const Plan& plan, const fs::path& out_dir, const std::set<RunKey>& completed, RunLog& log,
                          const RunnerOptions& options, std::ostream& progress_out) {
  const auto start = Clock::now();
  RunnerResult r;
  std::vector<Task> tasks;
  for (std::size_t i = 0; i < plan.items.size(); ++i)
    for (std::size_t v = 0; v < plan.variants.size(); ++v)
      for (std::size_t s = 0; s < plan.seeds.size(); ++s) {
        ++r.total;
        if (completed.count(RunKey{plan.items[i].key, plan.variants[v].name, plan.seeds[s]}) != 0)
          ++r.skipped;
        else
          tasks.push_back({i, v, s});
      }
  const std::size_t todo = options.stop_after > 0 ? std::min(options.stop_after, tasks.size()) : tasks.size();
  const std::vector<std::vector<Task>> groups = group_tasks(plan, tasks);
  Progress progress(progress_out, options, todo);
  std::atomic<std::size_t> next_group{0}, started{0}, failed{0};
  std::exception_ptr fatal;
  std::mutex fatal_mutex;
  const auto work = [&] {
    try {
      Worker worker(plan);
      for (std::size_t g = next_group++; g < groups.size(); g = next_group++) {
        FitCache fits;
        for (const Task& task : groups[g]) {
          if (started++ >= todo) return;
          const nlohmann::json row = run_one(plan, worker, fits, task, out_dir);
          if (row["status"] == "failed") ++failed;
          log.append(row);
          progress.done(row);
        }
      }
    } catch (...) {  // runs.jsonl cannot be written, or a metric plugin cannot be created
      const std::lock_guard<std::mutex> lock(fatal_mutex);
      if (!fatal) fatal = std::current_exception();
      next_group = groups.size();
    }
  };
  const int jobs = std::max(
      1, std::min<int>(options.jobs, static_cast<int>(std::max<std::size_t>(std::min(todo, groups.size()), 1))));
  std::vector<std::thread> threads;
  for (int j = 1; j < jobs; ++j) threads.emplace_back(work);
  work();
  for (auto& t : threads) t.join();
  if (fatal) std::rethrow_exception(fatal);
  r.ran = todo;
  r.failed = failed;
  r.complete = r.skipped + r.ran == r.total;
  r.seconds = since(start);
  return r;
}

}  // namespace inklearn::host::study
