#include "inklearn/host/schemas.hpp"

#include <algorithm>
#include <map>

#include "inklearn/core/errors.hpp"
#include "inklearn/host/version.hpp"

namespace inklearn::host {
namespace {

// Parsed once; a schema that is not JSON is a build defect, reported with its name.
const std::map<std::string, nlohmann::json>& parsed() {
  static const std::map<std::string, nlohmann::json> all = [] {
    std::map<std::string, nlohmann::json> out;
    for (std::size_t i = 0; i < detail::kEmbeddedSchemaCount; ++i) {
      const auto& entry = detail::kEmbeddedSchemas[i];
      try {
        out.emplace(entry.name, nlohmann::json::parse(entry.text));
      } catch (const nlohmann::json::parse_error& e) {
        throw ConfigError(std::string("embedded schema '") + entry.name + "' is not valid JSON: " + e.what());
      }
    }
    return out;
  }();
  return all;
}

}  // namespace

const char* version() { return INKLEARN_HOST_VERSION; }

std::vector<std::string> schema_names() {
  std::vector<std::string> names;
  for (const auto& [name, _] : parsed()) names.push_back(name);
  return names;
}

bool has_schema(const std::string& name) { return parsed().count(name) != 0; }

const nlohmann::json& schema(const std::string& name) {
  const auto& all = parsed();
  const auto it = all.find(name);
  if (it == all.end()) {
    std::string known;
    for (const auto& n : schema_names()) known += " " + n;
    throw ConfigError("unknown schema '" + name + "'; embedded schemas:" + known);
  }
  return it->second;
}

}  // namespace inklearn::host
