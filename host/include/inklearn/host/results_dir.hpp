#pragma once
/// \file results_dir.hpp
/// Atomic results folders: everything is written into `<out>.tmp-XXXXXX` beside the final
/// folder and renamed to `<out>` only by commit(), so a failure never leaves a half-written
/// results folder (the temporary one is removed when the object is destroyed uncommitted).
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "inklearn/host/config.hpp"

namespace inklearn::host {

/// An input file or folder of a command, named for messages ("the config", "the data file").
struct NamedInput {
  std::filesystem::path path;
  std::string what;
};

/// Refuses an output folder that is, or holds, one of `inputs` (compared after resolving
/// symbolic links): with --force it would be deleted, and without it the results would land
/// on the inputs. Inputs with an empty path are skipped.
/// \throws ConfigError naming `option`, the folder and the input.
void refuse_output_over_inputs(const std::filesystem::path& out, const std::vector<NamedInput>& inputs,
                               const std::string& option = "--out");

/// The files and folders a run config reads that are easy to know without running it: the
/// config itself, every existing path named in its `data` (image, stroke_data, hanzi_dir,
/// lasa_dir, font, ground truth; "@..." names are left out) and its plugin_paths.
std::vector<NamedInput> config_inputs(const LoadedConfig& config);

/// Installs handlers of SIGINT, SIGTERM and SIGHUP (the program's main() calls it) that remove
/// every temporary folder of a ResultsDir not yet committed and every registered temporary file,
/// stop the registered worker processes (SIGTERM, so that they remove theirs), then end the
/// process with status 128 + the signal (130 for SIGINT, 143 for SIGTERM). The handlers only make
/// async-signal-safe system calls; a signal that arrives while a folder is being moved into place
/// (commit) waits until the move is done.
void clean_up_on_interrupt();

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
  int interrupt_slot_ = -1;  ///< staging_'s entry in the folders an interrupt removes
  bool force_ = false;
  bool committed_ = false;
};

}  // namespace inklearn::host
