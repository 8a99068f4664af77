#pragma once
// A JSON Schema parsed once and used for many documents. Private to core: Params::resolve keeps
// one per parameter table (valijson's parse of a schema costs tens of microseconds, paid on every
// fit before), and validate_against_schema is one of these used once. valijson stays in the .cpp.
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "inklearn/core/json_schema.hpp"

namespace valijson {
class Schema;
}

namespace inklearn {

class CompiledSchema {
 public:
  /// \throws ConfigError "invalid JSON Schema: ..." when `schema` is not a draft-7 schema.
  explicit CompiledSchema(const nlohmann::json& schema);
  ~CompiledSchema();
  CompiledSchema(const CompiledSchema&) = delete;
  CompiledSchema& operator=(const CompiledSchema&) = delete;

  /// The violations of `document`, as validate_against_schema lists them. Safe to call from
  /// several threads at once (the parsed schema is only read).
  std::vector<SchemaViolation> validate(const nlohmann::json& document) const;

 private:
  std::unique_ptr<valijson::Schema> schema_;
};

/// Throws ConfigError "<what> is invalid:" with one line per violation (as require_valid does).
void throw_if_invalid(const std::vector<SchemaViolation>& violations, const std::string& what,
                      const std::string& pointer_prefix);

}  // namespace inklearn
