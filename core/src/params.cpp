#include "inklearn/core/params.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <mutex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "compiled_schema.hpp"
#include "inklearn/core/errors.hpp"
#include "inklearn/core/json_schema.hpp"
#include "manifest_check.hpp"

namespace inklearn {
namespace {

std::vector<std::string> split_choices(const char* choices) {
  std::vector<std::string> out;
  if (choices == nullptr) return out;
  std::string item;
  for (const char* p = choices;; ++p) {
    if (*p == '|' || *p == '\0') {
      out.push_back(item);
      item.clear();
      if (*p == '\0') break;
    } else {
      item += *p;
    }
  }
  return out;
}

nlohmann::json value_schema(const ParamSpec& s) {
  nlohmann::json v;
  switch (s.type) {
    case ParamType::kInteger:
      v = {{"type", "integer"}, {"minimum", s.min}, {"maximum", s.max}};
      break;
    case ParamType::kNumber:
      v = {{"type", "number"}, {"minimum", s.min}, {"maximum", s.max}};
      break;
    case ParamType::kBoolean:
      v = {{"type", "boolean"}};
      break;
    case ParamType::kString:
      v = {{"type", "string"}};
      break;
    case ParamType::kEnum:
      v = {{"type", "string"}, {"enum", split_choices(s.choices)}};
      break;
  }
  if (s.type == ParamType::kInteger) {
    // JSON Schema bounds for integers are written as integers when they are whole numbers.
    v["minimum"] = static_cast<long long>(s.min);
    v["maximum"] = static_cast<long long>(s.max);
  }
  if (s.allow_auto) v = {{"oneOf", nlohmann::json::array({v, {{"const", "auto"}}})}};
  return v;
}

// A C string of at most kMaxManifestText characters, or an error naming `what`.
std::string bounded(const char* text, const std::string& what) {
  if (text == nullptr) throw ConfigError("parameter table: " + what + " is missing (null)");
  const std::size_t n = strnlen(text, kMaxManifestText + 1);
  if (n > kMaxManifestText)
    throw ConfigError("parameter table: " + what + " is longer than " + std::to_string(kMaxManifestText) +
                      " characters (not a terminated string?)");
  return std::string(text, n);
}

void check_bounds(const ParamSpec& s, const std::string& row) {
  if (s.type != ParamType::kInteger && s.type != ParamType::kNumber) return;
  constexpr double kMaxExactInteger = 9007199254740992.0;  // 2^53
  if (!std::isfinite(s.min) || !std::isfinite(s.max) || !(s.min <= s.max))
    throw ConfigError("parameter table: " + row + " has bounds [" + std::to_string(s.min) + ", " +
                      std::to_string(s.max) + "]; they must be finite with min <= max");
  if (s.type == ParamType::kInteger && (std::fabs(s.min) > kMaxExactInteger || std::fabs(s.max) > kMaxExactInteger))
    throw ConfigError("parameter table: " + row + " is an integer with bounds beyond +-2^53");
}

}  // namespace

void check_param_table(const ParamTable& table) {
  if (table.count > kMaxParams)
    throw ConfigError("parameter table: " + std::to_string(table.count) + " rows, at most " +
                      std::to_string(kMaxParams) + " are allowed");
  if (table.count > 0 && table.specs == nullptr)
    throw ConfigError("parameter table: " + std::to_string(table.count) + " rows declared but the table is null");
  std::set<std::string> names;
  for (std::size_t i = 0; i < table.count; ++i) {
    const ParamSpec& s = table.specs[i];
    const std::string name = bounded(s.name, "the name of row " + std::to_string(i + 1));
    const std::string row = "'" + name + "' (row " + std::to_string(i + 1) + ")";
    if (name.empty()) throw ConfigError("parameter table: row " + std::to_string(i + 1) + " has an empty name");
    if (!names.insert(name).second) throw ConfigError("parameter table: " + row + " is declared twice");
    const auto type = static_cast<std::uint32_t>(s.type);
    if (type < static_cast<std::uint32_t>(ParamType::kInteger) || type > static_cast<std::uint32_t>(ParamType::kEnum))
      throw ConfigError("parameter table: " + row + " has unknown type " + std::to_string(type));
    check_bounds(s, row);
    if (s.type == ParamType::kEnum && bounded(s.choices, "the choices of " + row).empty())
      throw ConfigError("parameter table: " + row + " is an enum without choices");
    if (s.doc != nullptr) (void)bounded(s.doc, "the doc of " + row);
    const std::string text = bounded(s.default_json, "the default of " + row);
    nlohmann::json value;
    try {
      value = nlohmann::json::parse(text);
    } catch (const nlohmann::json::exception&) {
      throw ConfigError("parameter table: the default of " + row + " is not JSON: " + text);
    }
    const auto violations = validate_against_schema(value_schema(s), value);
    if (!violations.empty())
      throw ConfigError("parameter table: the default of " + row + " (" + text +
                        ") breaks its own row: " + violations.front().message);
  }
}

nlohmann::json params_schema(const ParamTable& table) {
  nlohmann::json props = nlohmann::json::object();
  for (const auto& s : table) {
    nlohmann::json v = value_schema(s);
    v["description"] = s.doc != nullptr ? s.doc : "";
    try {
      v["default"] = nlohmann::json::parse(s.default_json);
    } catch (const nlohmann::json::exception&) {
      throw ConfigError(std::string("parameter table: default of '") + s.name + "' is not JSON: " + s.default_json);
    }
    props[s.name] = v;
  }
  return {{"$schema", "http://json-schema.org/draft-07/schema#"},
          {"type", "object"},
          {"additionalProperties", false},
          {"properties", props}};
}

namespace {

// What Params::resolve needs of a table, built once per distinct table: its schema parsed by
// valijson, its defaults parsed from their JSON text, and the parameter objects that passed the
// schema already. A study creates its plugins per stroke and per run with a handful of distinct
// parameter objects, and valijson's visit of one is most of a plugin's creation. Validation is a
// function of the schema and the value alone, so a value seen valid before is valid again; values
// are compared by their serialisation, which tells 5 from 5.0 (the schema may accept only one).
class ResolvedTable {
 public:
  explicit ResolvedTable(const ParamTable& table) : schema_(params_schema(table)), defaults_(nlohmann::json::object()) {
    for (const auto& s : table) defaults_[s.name] = nlohmann::json::parse(s.default_json);
  }

  const nlohmann::json& defaults() const { return defaults_; }

  /// Throws ConfigError when `given` breaks the schema (see throw_if_invalid).
  void check(const nlohmann::json& given, const std::string& where) const {
    std::string text = given.dump();
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      if (std::find(valid_.begin(), valid_.end(), text) != valid_.end()) return;
    }
    throw_if_invalid(schema_.validate(given), "parameters", where);
    const std::lock_guard<std::mutex> lock(mutex_);
    if (valid_.size() == kRemembered) valid_.erase(valid_.begin());
    valid_.push_back(std::move(text));
  }

 private:
  /// Valid parameter objects remembered per table (the oldest forgotten first).
  static constexpr std::size_t kRemembered = 32;

  CompiledSchema schema_;
  nlohmann::json defaults_;
  mutable std::mutex mutex_;
  mutable std::vector<std::string> valid_;
};

// The table's whole content as a key. Not its address: a library unloaded and another loaded
// may reuse the address with another table.
std::string table_key(const ParamTable& table) {
  std::string key;
  const auto add_text = [&key](const char* text) {
    if (text != nullptr) key += text;
    key += '\0';
  };
  const auto add_bytes = [&key](const auto& value) { key.append(reinterpret_cast<const char*>(&value), sizeof value); };
  for (const auto& s : table) {
    add_text(s.name);
    add_text(s.default_json);
    add_text(s.choices);
    add_text(s.doc);
    add_bytes(s.type);
    add_bytes(s.min);
    add_bytes(s.max);
    add_bytes(s.allow_auto);
  }
  return key;
}

// Bounded: a host loads a few dozen tables at most, so the bound only matters for a program that
// builds tables on the fly.
std::shared_ptr<const ResolvedTable> resolved_table(const ParamTable& table) {
  static SharedCache<std::string, ResolvedTable> cache(256);
  return cache.get(table_key(table), [&] { return std::make_shared<const ResolvedTable>(table); });
}

}  // namespace

Params Params::resolve(const ParamTable& table, const nlohmann::json& values, const std::string& where) {
  const nlohmann::json empty = nlohmann::json::object();
  const nlohmann::json& given = values.is_null() ? empty : values;
  if (!given.is_object())
    throw ConfigError((where.empty() ? std::string("/") : where) + ": parameters must be a JSON object");
  // Unknown keys first, with the list of known ones: the most common mistake is a typo.
  for (const auto& [key, _] : given.items()) {
    bool known = false;
    for (const auto& s : table) known = known || key == s.name;
    if (!known) {
      std::ostringstream msg;
      msg << where << "/" << key << ": unknown parameter '" << key << "'; known parameters:";
      for (const auto& s : table) msg << " " << s.name;
      throw ConfigError(msg.str());
    }
  }
  const auto resolved = resolved_table(table);
  resolved->check(given, where);
  Params p;
  p.values_ = resolved->defaults();
  for (const auto& [key, value] : given.items()) p.values_[key] = value;
  return p;
}

const nlohmann::json& Params::at(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end()) throw ConfigError("parameter '" + name + "' is not declared in the plugin's table");
  return *it;
}

std::int64_t Params::integer(const std::string& name) const {
  const auto& v = at(name);
  if (!v.is_number_integer()) throw ConfigError("parameter '" + name + "' is not an integer (" + v.dump() + ")");
  return v.get<std::int64_t>();
}

double Params::number(const std::string& name) const {
  const auto& v = at(name);
  if (!v.is_number()) throw ConfigError("parameter '" + name + "' is not a number (" + v.dump() + ")");
  return v.get<double>();
}

bool Params::boolean(const std::string& name) const {
  const auto& v = at(name);
  if (!v.is_boolean()) throw ConfigError("parameter '" + name + "' is not a boolean (" + v.dump() + ")");
  return v.get<bool>();
}

std::string Params::string(const std::string& name) const {
  const auto& v = at(name);
  if (!v.is_string()) throw ConfigError("parameter '" + name + "' is not a string (" + v.dump() + ")");
  return v.get<std::string>();
}

bool Params::is_auto(const std::string& name) const {
  const auto& v = at(name);
  return v.is_string() && v.get<std::string>() == "auto";
}

void parse_param_assignment(const std::string& assignment, nlohmann::json& into) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) throw ConfigError("--param '" + assignment + "': expected key=value");
  const std::string key = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  try {
    into[key] = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception&) {
    into[key] = text;
  }
}

}  // namespace inklearn
