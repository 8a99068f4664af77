#pragma once
// Shared by the character-pipeline benchmarks: a config file with command-line patches, made
// ready to run (plugins resolved, options parsed) exactly as `inklearn run` does it.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pipelines/character/character.hpp"

namespace inklearn::bench {

/// A character config ready to run.
struct PreparedRun {
  host::LoadedConfig config;
  std::unique_ptr<PluginRegistry> registry;
  std::vector<host::ResolvedSlot> slots;
  host::character::Plugins plugins;
  host::character::Options options;
};

/// The config document of `file` with each patch "POINTER=JSON" applied (e.g.
/// "/mixture/plugin=\"gmm\"", "/character/deviation/enabled=false"; a value that is not JSON is
/// taken as a string) and its relative data paths made absolute.
/// \throws ConfigError on a malformed patch.
nlohmann::json patched_config(const std::filesystem::path& file, const std::vector<std::string>& patches);

/// `document` with its data replaced by character `hex` of the folder `hanzi_dir`.
nlohmann::json on_character(nlohmann::json document, const std::filesystem::path& hanzi_dir, const std::string& hex);

/// Validates `document` like a config file (schema, defaults, plugin slots), loads the plugins of
/// the build tree and parses the options.
PreparedRun prepare(const nlohmann::json& document);

/// The installed hanzi-writer-data package (scripts/setup-hanzi.sh; glyph::package_dir()), or empty
/// when it is not installed.
std::filesystem::path installed_hanzi_dir();

/// The 60 benchmark characters, as hex code points: the items of configs/table2-60.json.
std::vector<std::string> benchmark_characters();

}  // namespace inklearn::bench
