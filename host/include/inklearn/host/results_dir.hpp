#pragma once
/// \file results_dir.hpp
/// Atomic results folders: everything is written into `<out>.tmp-XXXXXX` beside the final
/// folder and renamed to `<out>` only by commit(), so a failure never leaves a half-written
/// results folder (the temporary one is removed when the object is destroyed uncommitted).
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

namespace inklearn::host {

class ResultsDir {
 public:
  /// Prepares to write `final_dir`. Without `force` an existing `final_dir` is an error (raised
  /// here, before anything is created); with `force` it is replaced at commit().
  /// \throws ConfigError (exists without force), DataError (cannot create the temporary folder).
  ResultsDir(std::filesystem::path final_dir, bool force);
  ~ResultsDir();
  ResultsDir(const ResultsDir&) = delete;
  ResultsDir& operator=(const ResultsDir&) = delete;

  /// The temporary folder everything is written into.
  const std::filesystem::path& staging() const { return staging_; }
  const std::filesystem::path& final_path() const { return final_; }
  /// `staging()/relative`, creating its parent folders.
  std::filesystem::path file(const std::string& relative) const;
  /// Writes a JSON document (2-space indent, trailing newline) to `staging()/relative`.
  void write_json(const std::string& relative, const nlohmann::json& document) const;

  /// Moves the staging folder to its final place (replacing an old one when forced).
  /// \throws DataError when the rename fails (the staging folder is then removed).
  void commit();

 private:
  std::filesystem::path final_;
  std::filesystem::path staging_;
  bool force_ = false;
  bool committed_ = false;
};

}  // namespace inklearn::host
