#pragma once
/// \file commands.hpp
/// The `inklearn` sub-commands as plain functions (the CLI in cli.cpp only parses arguments).
/// Each writes its normal output to `out`, progress to `progress`, and throws inklearn::Error
/// (or std::exception) on failure.
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include "inklearn/core/progress.hpp"
#include "inklearn/host/fit.hpp"

namespace inklearn::host {

using PathList = std::vector<std::filesystem::path>;

/// Every folder of `dirs` must exist. \throws ConfigError naming `option` and the folder.
void require_plugin_folders(const PathList& dirs, const std::string& option = "--plugin-path");

/// `inklearn plugins`: every loaded plugin (id, kind, version, summary, file) and every rejected
/// file with its reason; as JSON {"plugins": [...], "rejected": [...], "search_path": [...]}.
void list_plugins(const PathList& plugin_dirs, bool json, std::ostream& out);
/// `inklearn describe <id>`: kind, version, file, summary and the parameter table.
void describe_plugin(const std::string& id, const PathList& plugin_dirs, bool json, std::ostream& out);
/// `inklearn schema <name>`: an embedded document schema ("config", "fit-result", ...) or a
/// plugin's generated parameter schema.
void print_schema(const std::string& name, const PathList& plugin_dirs, std::ostream& out);
/// `inklearn validate <file>`: a config (schema, then plugins and their params), or with
/// `schema_name` != "config" any document against that embedded schema.
void validate_file(const std::filesystem::path& file, const std::string& schema_name, const PathList& plugin_dirs,
                   std::ostream& out);
/// `inklearn run <config> --out DIR`: validates, runs the pipeline, commits the results folder.
void run_config(const std::filesystem::path& config, const std::filesystem::path& out_dir, bool force,
                const PathList& plugin_dirs, ProgressSink& progress, std::ostream& out);
/// `inklearn fit ...`: see run_fit.
void fit_points(const FitOptions& options, const PathList& plugin_dirs, ProgressSink& progress, std::ostream& out);

/// The whole command line; returns the process exit code (0 success, 1 error, 2 usage error).
/// Errors are printed to `err` as one paragraph starting "inklearn: error: ".
int run_cli(int argc, const char* const* argv, std::ostream& out, std::ostream& err);

}  // namespace inklearn::host
