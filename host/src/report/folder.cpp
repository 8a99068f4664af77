// Reading a study folder for the report (see folder.hpp).
#include "report/folder.hpp"

#include <system_error>

#include "inklearn/core/errors.hpp"
#include "inklearn/core/json_schema.hpp"
#include "inklearn/host/study_runs.hpp"
#include "study/runner.hpp"

namespace inklearn::host::report {
namespace {

namespace fs = std::filesystem;

// The plan as study.resolved.json records it: what arrange() and the statistics need.
study::Plan plan_of(const nlohmann::json& r, const fs::path& file) {
  study::Plan plan;
  try {
    plan.study_file = r.at("study_file").get<std::string>();
    plan.study = r.at("study");
    plan.name = r.at("name").get<std::string>();
    plan.data_dir = r.at("data_dir").get<std::string>();
    for (const auto& i : r.at("items"))
      plan.items.push_back({i.at("key").get<std::string>(), i.at("label").get<std::string>(),
                            fs::path(i.at("file").get<std::string>())});
    for (const auto& v : r.at("variants"))
      plan.variants.push_back({v.at("name").get<std::string>(), v.value("description", std::string()),
                               v.value("config", nlohmann::json())});
    for (const auto& s : r.at("seeds")) plan.seeds.push_back(s.get<std::uint64_t>());
    for (const auto& m : r.at("metrics")) {
      study::MetricSpec spec;
      spec.id = m.at("id").get<std::string>();
      spec.name = m.value("name", spec.id);
      spec.direction = m.at("better") == "higher" ? MetricDirection::kHigherIsBetter : MetricDirection::kLowerIsBetter;
      spec.plugin = m.value("source", std::string()) == "plugin";
      spec.version = m.value("version", std::string());
      spec.params = m.value("params", nlohmann::json::object());
      plan.metrics.push_back(std::move(spec));
    }
  } catch (const nlohmann::json::exception& e) {
    throw DataError(file.string() + ": not a study-resolved document (" + e.what() + ")");
  }
  if (plan.items.empty() || plan.variants.empty() || plan.seeds.empty())
    throw DataError(file.string() + ": the study has no items, variants or seeds");
  return plan;
}

std::string count_text(std::size_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

}  // namespace

fs::path StudyFolder::run_folder(std::size_t variant, std::size_t unit) const {
  return study::run_folder(item_of(unit), plan.variants[variant], seed_of(unit));
}

StudyFolder read_study_folder(const fs::path& dir) {
  StudyFolder f;
  f.dir = dir;
  std::error_code ec;
  const fs::path resolved = dir / "study.resolved.json";
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw DataError(dir.string() +
                    ": is a file, not a study folder (`inklearn report` takes the folder that "
                    "`inklearn bench STUDY.json --out DIR` wrote)");
  if (!fs::is_directory(dir, ec)) throw DataError(dir.string() + ": no such folder");
  if (!fs::is_regular_file(resolved, ec))
    throw DataError(dir.string() +
                    ": not a study folder (no study.resolved.json; `inklearn bench STUDY.json --out DIR` writes one)");
  f.resolved = read_json_file(resolved.string());
  f.plan = plan_of(f.resolved, resolved);
  f.adapter = &study::find_adapter(f.resolved.value("pipeline", std::string()), resolved.string() + ": /pipeline");

  const fs::path log = dir / "runs.jsonl";
  study::RunLogContents contents = study::read_run_log(log);
  if (!fs::exists(log, ec)) f.notes.push_back("runs.jsonl is missing: no run was recorded");
  if (contents.partial_tail)
    f.notes.push_back(
        "runs.jsonl ends in a partly written line (the study was killed while writing it); it is left out");
  f.rows = std::move(contents.rows);
  f.results = study::arrange(f.plan, f.rows);
  f.summary_written = fs::is_regular_file(dir / "summary.md", ec);

  std::size_t not_run = 0, gone = 0;
  f.states.assign(f.plan.variants.size(), std::vector<RunState>(f.results.units, RunState::kNotRun));
  for (std::size_t v = 0; v < f.plan.variants.size(); ++v)
    for (std::size_t u = 0; u < f.results.units; ++u) {
      const nlohmann::json* row = f.results.rows[v][u];
      RunState& s = f.states[v][u];
      if (row == nullptr) {
        ++not_run;
        continue;
      }
      s = (*row)["status"] == "ok" ? RunState::kOk : RunState::kFailed;
      if (s == RunState::kOk && !fs::is_directory(dir / f.run_folder(v, u), ec)) {
        s = RunState::kFolderMissing;
        ++gone;
      }
    }
  if (not_run > 0)
    f.notes.push_back(count_text(not_run, "run is", "runs are") + " not in runs.jsonl (the study was stopped or " +
                      "interrupted; `inklearn bench STUDY.json --out DIR --resume` runs them)");
  if (!f.summary_written && not_run == 0)
    f.notes.push_back("summary.md is missing (the study was not summarised); the page computes the same statistics");
  if (gone > 0)
    f.notes.push_back(count_text(gone, "recorded run has", "recorded runs have") +
                      " no run folder any more: their values come from runs.jsonl, their pictures are missing");
  return f;
}

}  // namespace inklearn::host::report
