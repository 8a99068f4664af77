// Studies on Slurm (see slurm.hpp).
#include "study/slurm.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <map>
#include <ostream>
#include <sstream>
#include <thread>

#include "inklearn/core/errors.hpp"
#include "inklearn/core/json_schema.hpp"
#include "study/runner.hpp"

namespace inklearn::host::study {
namespace {

namespace fs = std::filesystem;

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

struct Output {
  int rc = -1;
  std::string text;  // stdout and stderr
};

// Runs a Slurm client program (found on PATH, no shell between) and collects what it prints.
Output run(const std::vector<std::string>& argv) {
  Output o;
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) return o;
  posix_spawn_file_actions_t actions;
  ::posix_spawn_file_actions_init(&actions);
  ::posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
  ::posix_spawn_file_actions_adddup2(&actions, fds[1], STDERR_FILENO);
  ::posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = -1;
  const int spawned = ::posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  ::posix_spawn_file_actions_destroy(&actions);
  ::close(fds[1]);
  if (spawned == 0) {
    char buf[4096];
    for (ssize_t n; (n = ::read(fds[0], buf, sizeof buf)) != 0;) {
      if (n > 0)
        o.text.append(buf, static_cast<std::size_t>(n));
      else if (errno != EINTR)
        break;
    }
  }
  ::close(fds[0]);
  int status = 0;
  if (spawned == 0 && ::waitpid(pid, &status, 0) == pid) o.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return o;
}

bool on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path != nullptr ? path : "");
  for (std::string d; std::getline(dirs, d, ':');)
    if (!d.empty() && ::access((fs::path(d) / program).c_str(), X_OK) == 0) return true;
  return false;
}

std::string first_line(const std::string& text) { return text.substr(0, text.find('\n')); }

}  // namespace

SlurmCluster read_slurm_cluster(const std::string& partition) {
  std::string missing;
  for (const char* p : {"sbatch", "squeue", "scontrol", "sinfo"})
    if (!on_path(p)) missing += std::string(missing.empty() ? "" : ", ") + p;
  if (!missing.empty())
    throw ConfigError("--slurm: Slurm's client programs are not on PATH (missing: " + missing +
                      "); install slurm-client on this machine and point SLURM_CONF at the cluster, or run "
                      "without --slurm (--jobs N, or --shard I/N with any other scheduler)");
  // Slurm's clients retry a missing configuration file for a minute before they give up.
  if (const char* conf = std::getenv("SLURM_CONF"); conf != nullptr && *conf != '\0') {
    std::error_code ec;
    if (!fs::is_regular_file(conf, ec))
      throw ConfigError(std::string("--slurm: SLURM_CONF names ") + conf +
                        ", which is not a file; point it at the cluster's slurm.conf (or unset it for the default)");
  }
  const Output config = run({"scontrol", "show", "config"});
  if (config.rc != 0)
    throw ConfigError("--slurm: cannot reach the Slurm controller (scontrol show config: " + first_line(config.text) +
                      "); is slurmctld running, and SLURM_CONF right?");
  SlurmCluster c;
  std::istringstream lines(config.text);
  for (std::string line; std::getline(lines, line);) {
    const std::size_t eq = line.find('=');
    if (eq == std::string::npos) continue;
    std::string key = line.substr(0, eq), value = line.substr(eq + 1);
    key.erase(key.find_last_not_of(' ') + 1);
    const unsigned long long v = std::strtoull(value.c_str(), nullptr, 10);
    if (key == "MaxArraySize" && v > 0) c.max_array_size = v;
    if (key == "MaxJobCount" && v > 0) c.max_job_count = v;
  }
  std::vector<std::string> args = {"sinfo", "-h", "-o", "%C"};
  if (!partition.empty()) args.insert(args.end(), {"-p", partition});
  const Output info = run(args);  // "allocated/idle/other/total"
  const std::size_t slash = info.text.rfind('/');
  if (info.rc == 0 && slash != std::string::npos)
    c.cpus = std::max<std::size_t>(1, std::strtoull(info.text.c_str() + slash + 1, nullptr, 10));
  return c;
}

namespace {

nlohmann::json key_json(const RunKey& k) { return nlohmann::json::array({k.item, k.variant, k.seed}); }

// The runs still to do, packed into tasks of whole groups, about `per_task` runs each.
std::vector<std::vector<RunKey>> pack(const Plan& plan, const std::set<RunKey>& skip, std::size_t per_task) {
  std::vector<std::vector<RunKey>> tasks;
  std::vector<RunKey> current;
  for (const auto& group : study_groups(plan)) {
    for (const Task& t : group) {
      const RunKey k{plan.items[t.item].key, plan.variants[t.variant].name, plan.seeds[t.seed]};
      if (skip.count(k) == 0) current.push_back(k);
    }
    if (current.size() >= per_task) tasks.push_back(std::move(current)), current.clear();
  }
  if (!current.empty()) tasks.push_back(std::move(current));
  return tasks;
}

// The runs whose marker in DIR/.running is held by a live process (docs: `bench status`).
std::set<RunKey> running_now(const Plan& plan, const fs::path& dir) {
  std::set<RunKey> keys;
  for (const auto& group : study_groups(plan))
    for (const Task& t : group) {
      const RunKey k{plan.items[t.item].key, plan.variants[t.variant].name, plan.seeds[t.seed]};
      if (run_in_progress(dir, k)) keys.insert(k);
    }
  return keys;
}

// Earlier submissions whose jobs are still queued or running: resubmitting would run them twice.
void refuse_if_queued(const fs::path& dir) {
  std::ifstream in(dir / "slurm" / "submissions.jsonl");
  for (std::string line; std::getline(in, line);) {
    const nlohmann::json s = nlohmann::json::parse(line, nullptr, false);
    if (s.is_discarded()) continue;
    std::string ids;
    for (const auto& id : s.at("jobs")) ids += (ids.empty() ? "" : ",") + id.get<std::string>();
    const Output q = run({"squeue", "-h", "-j", ids, "-o", "%i"});
    if (q.rc == 0 && q.text.find_first_not_of(" \n") != std::string::npos)
      throw ConfigError(dir.string() + ": submission " + std::to_string(s.at("submission").get<int>()) + " (jobs " +
                        ids + ") is still in the Slurm queue; wait for it (`inklearn bench status`) or scancel it");
  }
}

void write_script(const fs::path& file, const std::string& body) {
  std::ofstream out(file);
  out << "#!/bin/sh\n" << body << "\n";
  if (!out.flush()) throw DataError(file.string() + ": cannot write the job script");
  ::chmod(file.c_str(), 0755);
}

std::string submit(const std::vector<std::string>& argv) {
  const Output o = run(argv);
  const std::string id = first_line(o.text).substr(0, first_line(o.text).find(';'));
  if (o.rc != 0 || id.empty() || id.find_first_not_of("0123456789") != std::string::npos)
    throw ConfigError("--slurm: sbatch refused the job: " + first_line(o.text));
  return id;
}

// The command line every job of the study shares: the program, the study, DIR and its options.
std::string common_command(const StudyOptions& o, const fs::path& dir) {
  char exe[4096];
  const ssize_t n = ::readlink("/proc/self/exe", exe, sizeof exe - 1);
  std::string cmd = quote(n > 0 ? std::string(exe, static_cast<std::size_t>(n)) : "inklearn") + " bench " +
                    quote(fs::absolute(o.study_file).string()) + " --out " + quote(dir.string()) + " -q";
  if (o.data) cmd += " --data " + quote(fs::absolute(*o.data).string());
  for (const auto& p : o.plugin_dirs) cmd += " --plugin-path " + quote(fs::absolute(p).string());
  if (o.run_seconds) cmd += " --run-timeout " + std::to_string(*o.run_seconds);
  if (o.run_memory_mb) cmd += " --run-memory " + std::to_string(*o.run_memory_mb);
  return cmd;
}

// Waits until the summary is written: the marker of the submission's last task is there and its
// arrays have left the queue (a resubmission would refuse jobs still queued), or the summary job
// has ended (a task was killed or failed, so no task wrote the summary). The marker is looked at
// every 25 ms; squeue is asked quickly at first and after each change of the jobs' states,
// slowing to every 2 s while nothing changes, so that a long study keeps the controller no busier
// than before, and at every look once the marker is there.
void wait_for(const std::vector<std::string>& jobs, const std::string& summary_job, const fs::path& dir,
              const fs::path& marker, std::size_t total, bool quiet, std::ostream& err) {
  std::string ids;
  for (const auto& j : jobs) ids += j + ",";
  ids += summary_job;
  constexpr std::chrono::milliseconds kLook(25), kFirst(200), kSlowest(2000);
  std::chrono::milliseconds delay = kFirst, waited = kFirst;
  std::string last, printed;
  for (;; std::this_thread::sleep_for(kLook), waited += kLook) {
    std::error_code ec;
    const bool summarised = fs::exists(marker, ec);
    if (waited < delay && !summarised) continue;
    waited = std::chrono::milliseconds(0);
    const Output q = run({"squeue", "-h", "-j", ids, "-o", "%i %T"});
    delay = q.text == last ? std::min(delay * 2, kSlowest) : kFirst;
    last = q.text;
    std::map<std::string, int> states;
    std::istringstream lines(q.text);
    bool summary_alive = false, arrays_alive = false;
    for (std::string id, state; lines >> id >> state;) {
      ++states[state];
      (id == summary_job ? summary_alive : arrays_alive) = true;
    }
    if (!quiet) {  // a line whenever it says something new
      const RunLogContents c = read_run_log(dir / "runs.jsonl");
      std::size_t failed = 0;
      for (const auto& r : c.rows) failed += r.value("status", "") == "failed";
      std::ostringstream line;
      line << "[slurm] " << completed_runs(c).size() << "/" << total << " runs recorded (" << failed
           << " failed); jobs:";
      for (const auto& [state, n] : states) line << " " << n << " " << state;
      if (line.str() != printed) err << line.str() << std::endl;
      printed = line.str();
    }
    if (q.rc != 0 || !summary_alive || (summarised && !arrays_alive)) return;
  }
}

// The runs still to do (neither recorded in `done` nor running now) and the tasks they are packed into.
struct Packing {
  int cpus = 1;  // per task
  std::size_t todo = 0, total = 0, per_task = 1;
  std::vector<std::vector<RunKey>> tasks;
};

Packing pack_runs(const StudyOptions& o, const Plan& plan, const fs::path& dir, const std::set<RunKey>& done,
                  const SlurmCluster& cluster) {
  std::set<RunKey> skip = done;
  for (const RunKey& k : running_now(plan, dir)) skip.insert(k);
  Packing p;
  p.cpus = o.cpus_per_task > 0 ? o.cpus_per_task : o.jobs;
  for (const auto& group : study_groups(plan)) p.total += group.size();
  p.todo = p.total - std::min(p.total, skip.size());
  // Packing: one task per share of the cluster's CPUs (a task takes `cpus`), unless asked.
  const std::size_t slots = std::max<std::size_t>(1, cluster.cpus / static_cast<std::size_t>(p.cpus));
  p.per_task = o.runs_per_task > 0 ? o.runs_per_task : std::max<std::size_t>(1, (p.todo + slots - 1) / slots);
  p.tasks = pack(plan, skip, p.per_task);
  return p;
}

// Submission k of the study: its folder DIR/slurm, its manifest, and what its jobs share (the
// command line, sbatch's options).
struct Submission {
  int k = 1;
  fs::path sdir, manifest;
  std::string common;
  std::vector<std::string> base;

  fs::path script(const std::string& part) const {
    return sdir / ("submission-" + std::to_string(k) + "-" + part + ".sh");
  }
};

// The marker of a submission whose summary a task has written (summary_marker).
fs::path marker_of(const fs::path& manifest) { return manifest.string() + ".summarised"; }

// Writes the manifest of submission k: the runs of each task, which a job reads with --slurm-task.
void write_manifest(const fs::path& manifest, int k, const std::vector<std::vector<RunKey>>& tasks) {
  nlohmann::json doc = {{"format", "inklearn.slurm-submission"},
                        {"format_version", 1},
                        {"submission", k},
                        {"tasks", nlohmann::json::array()}};
  for (const auto& t : tasks) {
    nlohmann::json runs = nlohmann::json::array();
    for (const auto& key : t) runs.push_back(key_json(key));
    doc["tasks"].push_back(runs);
  }
  std::ofstream m(manifest);
  m << doc.dump() << "\n";
  if (!m.flush()) throw DataError(manifest.string() + ": cannot write the manifest");
}

// A new submission in DIR/slurm (numbered after the manifests there) with its manifest written.
Submission new_submission(const StudyOptions& o, const Plan& plan, const fs::path& dir,
                          const std::vector<std::vector<RunKey>>& tasks) {
  Submission s;
  s.sdir = dir / "slurm";
  std::error_code ec;
  fs::create_directories(s.sdir / "logs", ec);
  while (fs::exists(s.sdir / ("submission-" + std::to_string(s.k) + ".json"), ec)) ++s.k;
  s.manifest = s.sdir / ("submission-" + std::to_string(s.k) + ".json");
  write_manifest(s.manifest, s.k, tasks);
  s.common = common_command(o, dir);
  s.base = {"sbatch", "--parsable", "--job-name", "inklearn-" + plan.name};
  if (!o.partition.empty()) s.base.insert(s.base.end(), {"--partition", o.partition});
  if (!o.time_limit.empty()) s.base.insert(s.base.end(), {"--time", o.time_limit});
  return s;
}

// Submits the tasks as job arrays of at most `max_array` tasks, one script each; returns their job ids.
std::vector<std::string> submit_arrays(const Submission& s, const Packing& p, std::size_t max_array) {
  std::vector<std::string> jobs;
  for (std::size_t first = 0, a = 1; first < p.tasks.size(); first += max_array, ++a) {
    const std::size_t count = std::min(max_array, p.tasks.size() - first);
    const fs::path script = s.script("array-" + std::to_string(a));
    write_script(script, "exec " + s.common + " --resume --jobs " + std::to_string(p.cpus) + " --slurm-task " +
                             quote(s.manifest.string()) + ":$((" + std::to_string(first) + " + SLURM_ARRAY_TASK_ID))");
    std::vector<std::string> argv = s.base;
    argv.insert(argv.end(), {"--array", "0-" + std::to_string(count - 1), "--cpus-per-task", std::to_string(p.cpus),
                             "--output", (s.sdir / "logs" / "%A_%a.out").string(), script.string()});
    jobs.push_back(submit(argv));
  }
  return jobs;
}

// Submits the job that writes the summary once every job of `jobs` has ended; returns its id.
std::string submit_summary(const Submission& s, const std::vector<std::string>& jobs) {
  const fs::path script = s.script("summary");
  // Nothing to do when the last task has written the summary already (summary_marker).
  write_script(script, "[ -e " + quote(marker_of(s.manifest).string()) + " ] && exit 0\nexec " + s.common +
                           " --summary-only");
  std::string after = "afterany";
  for (const auto& j : jobs) after += ":" + j;
  std::vector<std::string> argv = s.base;
  argv.insert(argv.end(), {"--dependency", after, "--cpus-per-task", "1", "--output",
                           (s.sdir / "logs" / "summary-%j.out").string(), script.string()});
  return submit(argv);
}

// Appends the submission to DIR/slurm/submissions.jsonl and says what was submitted on `out`.
void record_submission(const Submission& s, const Packing& p, const std::vector<std::string>& jobs,
                       const std::string& summary_job, std::ostream& out) {
  {
    nlohmann::json record = {{"submission", s.k},          {"manifest", s.manifest.string()}, {"jobs", jobs},
                             {"summary_job", summary_job}, {"tasks", p.tasks.size()},         {"runs", p.todo}};
    std::ofstream log(s.sdir / "submissions.jsonl", std::ios::app);
    log << record.dump() << "\n";
  }
  out << "slurm: submission " << s.k << ": " << p.todo << " runs in " << p.tasks.size() << " tasks of about "
      << p.per_task << " runs (" << p.cpus << " CPUs each) as " << jobs.size() << " job array"
      << (jobs.size() > 1 ? "s" : "") << " (";
  for (std::size_t j = 0; j < jobs.size(); ++j) out << (j ? ", " : "") << jobs[j];
  out << "), summary job " << summary_job << "\n";
}

}  // namespace

void submit_to_slurm(const StudyOptions& o, const SlurmCluster& cluster, const Plan& plan, const fs::path& dir,
                     const std::set<RunKey>& done, std::ostream& out, std::ostream& err) {
  refuse_if_queued(dir);
  const Packing p = pack_runs(o, plan, dir, done, cluster);
  if (p.tasks.empty()) {
    out << "slurm: nothing to submit: every run is recorded in " << (dir / "runs.jsonl").string() << "\n";
    return;
  }
  const std::size_t max_array =
      std::min(o.max_array > 0 ? o.max_array : cluster.max_array_size, cluster.max_array_size);
  if (p.tasks.size() + 1 > cluster.max_job_count)
    throw ConfigError("--slurm: " + std::to_string(p.tasks.size()) + " tasks exceed the cluster's MaxJobCount of " +
                      std::to_string(cluster.max_job_count) + "; pack more runs per task (--runs-per-task)");

  const Submission s = new_submission(o, plan, dir, p.tasks);
  const std::vector<std::string> jobs = submit_arrays(s, p, max_array);
  const std::string summary_job = submit_summary(s, jobs);
  record_submission(s, p, jobs, summary_job, out);
  if (o.no_wait) {
    out << "not waiting: follow it with `inklearn bench status " << dir.string() << "`\n";
    return;
  }
  wait_for(jobs, summary_job, dir, marker_of(s.manifest), p.total, o.quiet, err);
  const std::set<RunKey> now = completed_runs(read_run_log(dir / "runs.jsonl"));
  if (now.size() < p.total)
    throw DataError(dir.string() + ": the Slurm jobs ended with " + std::to_string(p.total - now.size()) + " of " +
                    std::to_string(p.total) + " runs not recorded (a task was killed or failed; its log is in " +
                    (s.sdir / "logs").string() + "); resubmit them with --resume --slurm");
  out << "summary: " << (dir / "summary.md").string() << "\n";
}

fs::path summary_marker(const std::string& spec) { return marker_of(spec.substr(0, spec.rfind(':'))); }

std::set<RunKey> slurm_task_runs(const std::string& spec) {
  const std::size_t colon = spec.rfind(':');
  if (colon == std::string::npos) throw ConfigError("--slurm-task " + spec + ": expected MANIFEST:INDEX");
  const std::string file = spec.substr(0, colon);
  const nlohmann::json doc = read_json_file(file);
  const std::size_t index = std::strtoull(spec.c_str() + colon + 1, nullptr, 10);
  if (!doc.contains("tasks") || index >= doc["tasks"].size())
    throw ConfigError("--slurm-task " + spec + ": the manifest has no task " + std::to_string(index));
  std::set<RunKey> keys;
  for (const auto& k : doc["tasks"][index])
    keys.insert({k.at(0).get<std::string>(), k.at(1).get<std::string>(), k.at(2).get<std::uint64_t>()});
  return keys;
}

}  // namespace inklearn::host::study
