#pragma once
/// \file json_schema.hpp
/// JSON Schema validation (valijson behind the curtain; valijson stays out of this header).
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "inklearn/core/export.hpp"

namespace inklearn {

/// One violation: the JSON pointer of the offending value and the rule it breaks.
struct SchemaViolation {
  std::string pointer;  ///< e.g. "/mixture/params/tol" ("" = the document root)
  std::string message;  ///< e.g. "Value 0 is less than the minimum of 1"
};

/// Validates `document` against `schema` (draft 7). Empty result = valid. Only the violations
/// themselves are listed (not the chain of enclosing schemas that failed because of them), an
/// unknown key (additionalProperties: false) at its own pointer, the deepest pointers first.
INKLEARN_CORE_EXPORT std::vector<SchemaViolation> validate_against_schema(const nlohmann::json& schema,
                                                                          const nlohmann::json& document);

/// As validate_against_schema, but throws ConfigError listing every violation, each line
/// "<what>: <prefix><pointer>: <message>".
INKLEARN_CORE_EXPORT void require_valid(const nlohmann::json& schema, const nlohmann::json& document,
                                        const std::string& what, const std::string& pointer_prefix = "");

/// Reads and parses a JSON file. \throws ConfigError naming the file (missing, or parse error
/// with line/column).
INKLEARN_CORE_EXPORT nlohmann::json read_json_file(const std::string& path);

}  // namespace inklearn
