#pragma once
/// \file config.hpp
/// Loading run configurations: JSON validated against the embedded schemas/config.schema.json,
/// then completed with the schema's `default` values (docs/configs.md documents every field).
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

namespace inklearn::host {

/// The only config schema_version this host reads.
inline constexpr int kConfigSchemaVersion = 1;

struct LoadedConfig {
  std::filesystem::path file;  ///< absolute path of the config file
  std::filesystem::path dir;   ///< its folder: relative paths in the config are relative to it
  nlohmann::json document;     ///< as written
  nlohmann::json resolved;     ///< with every schema default filled; "name" defaults to the file stem
};

/// Reads `file`, validates it (ConfigError listing each violation as "<pointer>: <rule>") and
/// fills the defaults. Plugin slots are not checked here (see resolve_slots in pipeline.hpp).
LoadedConfig load_config(const std::filesystem::path& file);

/// `document` completed with the `default` of every absent property, recursively, following
/// `$ref` ("#/definitions/..."), `allOf` and the `then` branch of an `if` the document meets.
/// The document must already be valid against `schema`.
nlohmann::json with_schema_defaults(const nlohmann::json& schema, const nlohmann::json& document);

}  // namespace inklearn::host
