#pragma once
/// \file params.hpp
/// Plugin parameters. Each plugin declares its parameters once, as a plain table of ParamSpec
/// (readable before any plugin code runs). The same table yields the plugin's JSON Schema,
/// validates user values (unknown keys are errors) and fills defaults.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "inklearn/core/export.hpp"

namespace inklearn {

/// The type of one parameter.
enum class ParamType : std::uint32_t {
  kInteger = 1,  ///< JSON integer in [min, max]
  kNumber = 2,   ///< JSON number in [min, max]
  kBoolean = 3,  ///< JSON true/false
  kString = 4,   ///< free JSON string
  kEnum = 5,     ///< one of `choices` ("a|b|c")
};

/// One row of a plugin's parameter table (POD, part of the plugin descriptor ABI).
struct ParamSpec {
  const char* name;          ///< key in the config, snake_case
  ParamType type;            ///< value type
  const char* default_json;  ///< default as JSON text ("8", "1e-6", "\"kmeans++\"", "true")
  double min;                ///< inclusive lower bound (integers and numbers)
  double max;                ///< inclusive upper bound (integers and numbers)
  const char* choices;       ///< kEnum: '|'-separated values; otherwise nullptr
  bool allow_auto;           ///< the string "auto" is also accepted (e.g. components: "auto")
  const char* doc;           ///< one sentence: what it does, unit, effect of larger values
};

/// The parameter table of a plugin, as (pointer, count).
struct ParamTable {
  const ParamSpec* specs = nullptr;
  std::size_t count = 0;
  const ParamSpec* begin() const { return specs; }
  const ParamSpec* end() const { return specs + count; }
};

/// JSON Schema (draft 7) of an object holding the parameters of `table`;
/// `additionalProperties` is false, so unknown keys are rejected.
INKLEARN_CORE_EXPORT nlohmann::json params_schema(const ParamTable& table);

/// Validated parameter values with every default filled. Plugins read them with typed getters;
/// a getter for an undeclared name or the wrong type throws ConfigError (a plugin bug).
class INKLEARN_CORE_EXPORT Params {
 public:
  Params() = default;
  /// Validates `values` (a JSON object or null) against `table`, fills defaults.
  /// \param where JSON pointer of `values` in its document, used in error messages.
  /// \throws ConfigError naming the pointer and the violated rule.
  static Params resolve(const ParamTable& table, const nlohmann::json& values, const std::string& where = "");

  std::int64_t integer(const std::string& name) const;
  double number(const std::string& name) const;
  bool boolean(const std::string& name) const;
  std::string string(const std::string& name) const;
  /// True when the parameter holds the string "auto" (only for allow_auto parameters).
  bool is_auto(const std::string& name) const;
  /// All values, defaults included (for recording the resolved config).
  const nlohmann::json& json() const { return values_; }

 private:
  const nlohmann::json& at(const std::string& name) const;
  nlohmann::json values_ = nlohmann::json::object();
};

/// Parses `key=value` (value as JSON, falling back to a plain string) into `into[key]`.
/// Used by `inklearn fit --param`. \throws ConfigError on a missing '='.
INKLEARN_CORE_EXPORT void parse_param_assignment(const std::string& assignment, nlohmann::json& into);

}  // namespace inklearn
