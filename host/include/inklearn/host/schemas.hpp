#pragma once
/// \file schemas.hpp
/// The JSON Schemas of schemas/*.schema.json, embedded into the binary at build time so that
/// `inklearn` validates documents from any working folder.
#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace inklearn::host {

/// Names of the embedded schemas ("config", "fit-result", ...), sorted.
std::vector<std::string> schema_names();
/// True when `name` is an embedded schema.
bool has_schema(const std::string& name);
/// The parsed schema `name` (from schemas/<name>.schema.json).
/// \throws ConfigError "unknown schema" listing the embedded ones.
const nlohmann::json& schema(const std::string& name);

namespace detail {
struct EmbeddedSchema {
  const char* name;
  const char* text;
};
extern const EmbeddedSchema kEmbeddedSchemas[];
extern const std::size_t kEmbeddedSchemaCount;
}  // namespace detail

}  // namespace inklearn::host
