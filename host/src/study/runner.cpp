// Parallel execution of a study's runs (see runner.hpp).
#include "study/runner.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cctype>
#include <chrono>
#include <cmath>
#include <exception>
#include <map>
#include <mutex>
#include <optional>
#include <ostream>
#include <utility>

#include "inklearn/core/errors.hpp"
#include "inklearn/host/compare.hpp"
#include "inklearn/host/results_dir.hpp"
#include "io/image.hpp"
#include "study/workers.hpp"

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

// What the workers share: one instance of every metric plugin, made before they are forked.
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

// DIR/.running/<item>__<variant>__seed-<n>, flock()ed while the run is in progress: `bench
// status` counts a marker it cannot lock as running (the lock dies with its process).
class RunningMark {
 public:
  RunningMark(const fs::path& out_dir, const nlohmann::json& head) {
    const fs::path dir = out_dir / ".running";
    std::error_code ec;
    fs::create_directories(dir, ec);
    file_ = dir / running_mark_name(head["item"].get<std::string>(), head["variant"].get<std::string>(),
                                    head["seed"].get<std::uint64_t>());
    fd_ = ::open(file_.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ >= 0) ::flock(fd_, LOCK_EX);
  }
  ~RunningMark() {
    if (fd_ < 0) return;
    std::error_code ec;
    fs::remove(file_, ec);
    ::close(fd_);
  }
  RunningMark(const RunningMark&) = delete;
  RunningMark& operator=(const RunningMark&) = delete;

 private:
  fs::path file_;
  int fd_ = -1;
};

// The first fields of a run's row.
nlohmann::json row_head(const Plan& plan, const Task& t) {
  const Item& item = plan.items[t.item];
  const Variant& variant = plan.variants[t.variant];
  const std::uint64_t seed = plan.seeds[t.seed];
  return {{"item", item.key},
          {"label", item.label},
          {"variant", variant.name},
          {"seed", seed},
          {"run_dir", run_folder(item, variant, seed).string()}};
}

// The row of a run that could not be done: status failed, every metric null.
nlohmann::json failed_row(const Plan& plan, const Task& t, const std::string& error, double seconds) {
  nlohmann::json row = row_head(plan, t), values = nlohmann::json::object();
  for (const auto& m : plan.metrics) values[m.id] = nullptr;
  row["status"] = "failed";
  row["error"] = one_line(error);
  row["metrics"] = values;
  row["unavailable"] = nlohmann::json::object();
  row["stages"] = nlohmann::json::object();
  row["seconds"] = seconds;
  return row;
}

// A run's error, with the per-run memory limit named when the error is one that running out of
// address space causes: an allocation that failed, and also a library or file that could not be
// mapped (the dynamic linker's "failed to map segment", mmap's "Cannot allocate memory").
std::string with_memory_note(std::string error, std::uint64_t limit_mb) {
  if (limit_mb == 0) return error;
  std::string lower = error;
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  bool memory = false;
  for (const char* sign : {"memory", "bad_alloc", "allocat", "map ", "mmap", "failed to map"})
    memory = memory || lower.find(sign) != std::string::npos;
  if (!memory) return error;
  const std::string mb = std::to_string(limit_mb);
  if (lower.find("out of memory") != std::string::npos || lower.find("bad_alloc") != std::string::npos)
    return error + " (the per-run memory limit is " + mb + " MiB: limits.run_memory_mb, --run-memory)";
  return error + " (the run may have hit its memory limit: the per-run memory limit is " + mb +
         " MiB: limits.run_memory_mb, --run-memory; raise it, or 0 for no limit)";
}

nlohmann::json run_one(const Plan& plan, Worker& worker, FitCache& fits, const Task& t, const fs::path& out_dir,
                       const RunnerOptions& options) {
  const auto start = Clock::now();
  const Item& item = plan.items[t.item];
  const std::uint64_t seed = plan.seeds[t.seed];
  const fs::path folder = run_folder(item, plan.variants[t.variant], seed);
  nlohmann::json row = row_head(plan, t);
  const RunningMark running(out_dir, row);
  nlohmann::json values = nlohmann::json::object(), unavailable = nlohmann::json::object(),
                 stages = nlohmann::json::object();
  try {
    const PreparedRun& prepared = plan.runs[t.item][t.variant];
    if (!prepared.prepared) throw AlgorithmError("the study plan did not prepare this run (" + folder.string() + ")");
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
    return failed_row(plan, t, with_memory_note(e.what(), options.run_memory_mb), since(start));
  } catch (...) {
    return failed_row(plan, t, "the run threw an exception that is not a std::exception", since(start));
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

std::vector<std::vector<Task>> study_groups(const Plan& plan) {
  std::vector<std::vector<Task>> groups;
  std::map<std::pair<std::size_t, std::size_t>, std::size_t> index;
  for (std::size_t i = 0; i < plan.items.size(); ++i)
    for (std::size_t v = 0; v < plan.variants.size(); ++v) {
      const std::string key = plan.adapter->fit_sharing_key(plan.runs[i][v].config.resolved);
      for (std::size_t s = 0; s < plan.seeds.size(); ++s) {
        if (key.empty()) {
          groups.push_back({{i, v, s}});
          continue;
        }
        const auto [it, added] = index.try_emplace({i, s}, groups.size());
        if (added) groups.emplace_back();
        groups[it->second].push_back({i, v, s});
      }
    }
  return groups;
}

std::vector<std::vector<Task>> shard_groups(std::vector<std::vector<Task>> groups, const Shard& shard) {
  const std::size_t n = groups.size();
  const std::size_t from = n * shard.index / shard.count, to = n * (shard.index + 1) / shard.count;
  return {std::make_move_iterator(groups.begin() + static_cast<std::ptrdiff_t>(from)),
          std::make_move_iterator(groups.begin() + static_cast<std::ptrdiff_t>(to))};
}

std::string running_mark_name(const std::string& item, const std::string& variant, std::uint64_t seed) {
  return item + "__" + variant + "__seed-" + std::to_string(seed);
}

bool run_in_progress(const fs::path& out_dir, const RunKey& key) {
  const fs::path mark = out_dir / ".running" / running_mark_name(key.item, key.variant, key.seed);
  const int fd = ::open(mark.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool busy = ::flock(fd, LOCK_EX | LOCK_NB) != 0;
  ::close(fd);
  return busy;
}

fs::path run_folder(const Item& item, const Variant& variant, std::uint64_t seed) {
  return fs::path("runs") / item.key / variant.name / ("seed-" + std::to_string(seed));
}

RunnerResult execute_runs(const Plan& plan, const fs::path& out_dir, const std::set<RunKey>& completed, RunLog& log,
                          const RunnerOptions& options, std::ostream& progress_out) {
  const auto start = Clock::now();
  RunnerResult r;
  std::vector<std::vector<Task>> groups;
  std::size_t pending = 0;
  for (const auto& all : shard_groups(study_groups(plan), options.shard)) {
    std::vector<Task> todo_here;
    for (const Task& t : all) {
      const RunKey key{plan.items[t.item].key, plan.variants[t.variant].name, plan.seeds[t.seed]};
      if (options.only && options.only->count(key) == 0) continue;
      ++r.total;
      if (completed.count(key) != 0)
        ++r.skipped;
      else
        todo_here.push_back(t);
    }
    pending += todo_here.size();
    if (!todo_here.empty()) groups.push_back(std::move(todo_here));
  }
  const std::size_t todo = options.stop_after > 0 ? std::min(options.stop_after, pending) : pending;
  std::size_t budget = todo;  // --stop-after: the first `todo` runs of the groups, in order
  for (auto& g : groups) {
    if (g.size() > budget) g.resize(budget);
    budget -= g.size();
  }
  Progress progress(progress_out, options, todo);
  std::size_t failed = 0;
  Worker worker(plan);
  WorkerCalls calls;
  calls.run = [&](const Task& task, FitCache& fits) { return run_one(plan, worker, fits, task, out_dir, options); };
  calls.failed = [&](const Task& task, const std::string& error, double seconds) {
    return failed_row(plan, task, error, seconds);
  };
  calls.done = [&](const nlohmann::json& row) {
    if (row["status"] == "failed") ++failed;
    log.append(row);
    progress.done(row);
  };
  run_in_workers(groups, WorkerLimits{options.jobs, options.run_seconds, options.run_memory_mb}, calls);
  r.ran = todo;
  r.failed = failed;
  r.complete = r.skipped + r.ran == r.total;
  r.seconds = since(start);
  return r;
}

}  // namespace inklearn::host::study
