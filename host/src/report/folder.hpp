#pragma once
// A study folder read back for the report (docs/report.md): the study as study.resolved.json
// records it (no plugins are loaded, so a report can be made anywhere the folder is), the rows of
// runs.jsonl arranged like the summary arranges them, and what is missing.
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "study/plan.hpp"
#include "study/summary.hpp"

namespace inklearn::host::report {

/// What became of one run (item x variant x seed) of the plan.
enum class RunState { kOk = 0, kFailed = 1, kNotRun = 2, kFolderMissing = 3 };

struct StudyFolder {
  std::filesystem::path dir;
  nlohmann::json resolved;  ///< study.resolved.json
  study::Plan plan;         ///< items, variants, metrics, seeds, study; no registry, no pipeline
  const study::PipelineAdapter* adapter = nullptr;
  std::vector<nlohmann::json> rows;           ///< runs.jsonl, file order
  study::Results results;                     ///< rows arranged by the plan ([variant][unit])
  std::vector<std::vector<RunState>> states;  ///< [variant][unit]
  bool summary_written = false;               ///< summary.md is there (the study finished)
  std::vector<std::string> notes;             ///< what is missing, in words

  std::size_t seeds() const { return plan.seeds.size(); }
  const study::Item& item_of(std::size_t unit) const { return plan.items[unit / seeds()]; }
  std::uint64_t seed_of(std::size_t unit) const { return plan.seeds[unit % seeds()]; }
  /// The run's folder, relative to the study folder.
  std::filesystem::path run_folder(std::size_t variant, std::size_t unit) const;
};

/// Reads `dir`. \throws DataError when it holds no study.resolved.json or a file is damaged.
StudyFolder read_study_folder(const std::filesystem::path& dir);

}  // namespace inklearn::host::report
