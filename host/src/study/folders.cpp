// `inklearn bench merge` and `inklearn bench status` (see study.hpp): folders of a study.
#include <fstream>
#include <map>
#include <ostream>

#include "inklearn/core/errors.hpp"
#include "inklearn/core/json_schema.hpp"
#include "inklearn/host/results_dir.hpp"
#include "inklearn/host/study.hpp"
#include "study/figures.hpp"
#include "study/plan.hpp"
#include "study/runner.hpp"
#include "study/summary.hpp"

namespace inklearn::host::study {
namespace {

namespace fs = std::filesystem;

// Every run of the study a study.resolved.json describes, as keys in plan order.
std::vector<RunKey> recorded_runs(const nlohmann::json& resolved) {
  std::vector<RunKey> keys;
  for (const auto& item : resolved.at("items"))
    for (const auto& variant : resolved.at("variants"))
      for (const auto& seed : resolved.at("seeds"))
        keys.push_back(
            {item.at("key").get<std::string>(), variant.at("name").get<std::string>(), seed.get<std::uint64_t>()});
  return keys;
}

// Hard links when the folders share a file system (fast, no space), else copies.
void copy_tree(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  fs::create_directories(to.parent_path(), ec);
  fs::copy(from, to, fs::copy_options::recursive | fs::copy_options::create_hard_links, ec);
  if (!ec) return;
  fs::remove_all(to, ec);
  fs::copy(from, to, fs::copy_options::recursive, ec);
  if (ec) throw DataError(from.string() + ": cannot copy to " + to.string() + " (" + ec.message() + ")");
}

// The row kept for each run over all folders: the first ok one, else the first failed one. Two
// ok rows of one run with different metrics mean the folders did not run the same study.
std::map<RunKey, std::pair<nlohmann::json, fs::path>> merged_rows(const std::vector<fs::path>& dirs) {
  std::map<RunKey, std::pair<nlohmann::json, fs::path>> rows;
  for (const fs::path& dir : dirs)
    for (auto& row : read_run_log(dir / "runs.jsonl").rows) {
      const RunKey key = run_key(row);
      const auto it = rows.find(key);
      if (it == rows.end()) {
        rows.emplace(key, std::make_pair(std::move(row), dir));
        continue;
      }
      const bool ok = row.value("status", "") == "ok", kept_ok = it->second.first.value("status", "") == "ok";
      if (ok && kept_ok && row.at("metrics") != it->second.first.at("metrics"))
        throw ConfigError("run " + key.item + " " + key.variant + " seed " + std::to_string(key.seed) + " is in " +
                          it->second.second.string() + " and " + dir.string() +
                          " with different metrics: the folders are not shards of one study");
      if (ok && !kept_ok) it->second = {std::move(row), dir};
    }
  return rows;
}

}  // namespace

nlohmann::json read_study_folder_resolved(const fs::path& dir) {
  const fs::path file = dir / "study.resolved.json";
  std::error_code ec;
  if (!fs::exists(dir, ec))
    throw ConfigError(dir.string() + ": no such folder (a study folder, written by `inklearn bench`)");
  if (!fs::is_directory(dir, ec))
    throw ConfigError(dir.string() + ": is a file, not a study folder (a folder written by `inklearn bench`)");
  if (!fs::is_regular_file(file, ec))
    throw ConfigError(dir.string() + ": not a study folder (no study.resolved.json; `inklearn bench` writes it)");
  return read_json_file(file.string());
}

void merge_studies(const std::vector<fs::path>& dirs, const fs::path& out_dir, const std::vector<fs::path>& plugin_dirs,
                   std::ostream& out, bool force) {
  if (dirs.empty()) throw ConfigError("bench merge: name the study folders to merge");
  std::vector<fs::path> abs;
  std::vector<NamedInput> inputs;
  for (const auto& d : dirs) {
    abs.push_back(fs::absolute(d).lexically_normal());
    inputs.push_back({abs.back(), "the study folder " + d.string() + " being merged"});
  }
  refuse_output_over_inputs(out_dir, inputs);
  const nlohmann::json first = read_study_folder_resolved(abs.front());
  for (std::size_t i = 1; i < abs.size(); ++i) {
    const nlohmann::json other = read_study_folder_resolved(abs[i]);
    if (other.at("identity") != first.at("identity"))
      throw ConfigError(abs[i].string() + " holds another study than " + abs.front().string() + " ('" +
                        other.value("name", "") + "' vs '" + first.value("name", "") +
                        "': items, variants, metrics, seeds or data differ); only shards of one study merge");
  }
  const Plan plan = make_plan(first.at("study_file").get<std::string>(),
                              fs::path(first.at("data_dir").get<std::string>()), plugin_dirs);
  if (plan.identity() != first.at("identity"))
    throw ConfigError(plan.study_file.string() + ": the study file changed since " + abs.front().string() +
                      " was run; merge needs the study as it was");
  refuse_output_over_inputs(out_dir, {{plan.study_file, "the study file"}, {plan.data_dir, "the study's data folder"}});
  const auto rows = merged_rows(abs);

  ResultsDir results(fs::absolute(out_dir).lexically_normal(), force);
  const fs::path stage = results.staging();
  std::string lines;
  std::size_t missing = 0;
  std::vector<nlohmann::json> kept;
  for (const RunKey& key : recorded_runs(first)) {
    const auto it = rows.find(key);
    if (it == rows.end()) {
      ++missing;
      continue;
    }
    const auto& [row, from] = it->second;
    lines += row.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
    kept.push_back(row);
    std::error_code ec;
    const fs::path run_dir = from / row.at("run_dir").get<std::string>();
    if (fs::is_directory(run_dir, ec)) copy_tree(run_dir, stage / row.at("run_dir").get<std::string>());
  }
  results.write_json("study.resolved.json", first);
  {
    std::ofstream log(stage / "runs.jsonl", std::ios::binary);
    log << lines;
    if (!log.flush()) throw DataError((stage / "runs.jsonl").string() + ": cannot write (disk full?)");
  }
  out << "merged " << kept.size() << " runs of " << abs.size() << " folders";
  if (missing == 0) {
    const Results arranged = arrange(plan, kept);
    write_summary(plan, arranged, stage);
    write_figures(plan, arranged, stage);
  }
  results.commit();
  out << " into " << results.final_path().string() << "\n";
  if (missing > 0)
    out << missing << " runs are in none of the folders, so there is no summary yet: run them with `inklearn bench "
        << plan.study_file.string() << " --out " << results.final_path().string() << " --resume`\n";
  else
    out << "summary: " << (results.final_path() / "summary.md").string() << "\n";
}

void study_status(const fs::path& dir, std::ostream& out) {
  const nlohmann::json resolved = read_study_folder_resolved(dir);
  const std::vector<RunKey> all = recorded_runs(resolved);
  std::map<RunKey, std::string> status;
  for (const auto& row : read_run_log(dir / "runs.jsonl").rows) status.emplace(run_key(row), row.value("status", ""));
  std::size_t done = 0, failed = 0, running = 0, pending = 0;
  for (const RunKey& key : all) {
    const auto it = status.find(key);
    if (it != status.end()) {
      (it->second == "ok" ? done : failed) += 1;
      continue;
    }
    (run_in_progress(dir, key) ? running : pending) += 1;
  }
  out << resolved.value("name", "") << ": " << all.size() << " runs: " << done << " done, " << failed << " failed, "
      << pending << " pending, " << running << " running\n";
  std::ifstream subs(dir / "slurm" / "submissions.jsonl");
  for (std::string line; std::getline(subs, line);) {
    const nlohmann::json s = nlohmann::json::parse(line, nullptr, false);
    if (s.is_discarded()) continue;
    out << "slurm submission " << s.value("submission", 0) << ": " << s.value("runs", 0) << " runs in "
        << s.value("tasks", 0) << " tasks, job arrays";
    for (const auto& j : s.value("jobs", nlohmann::json::array())) out << " " << j.get<std::string>();
    out << ", summary job " << s.value("summary_job", "") << "\n";
  }
  std::error_code ec;
  if (fs::exists(dir / "summary.md", ec)) out << "summary: " << (dir / "summary.md").string() << "\n";
}

}  // namespace inklearn::host::study
