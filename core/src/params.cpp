#include "inklearn/core/params.hpp"

#include <sstream>

#include "inklearn/core/errors.hpp"
#include "inklearn/core/json_schema.hpp"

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

}  // namespace

nlohmann::json params_schema(const ParamTable& table) {
  nlohmann::json props = nlohmann::json::object();
  for (const auto& s : table) {
    nlohmann::json v = value_schema(s);
    v["description"] = s.doc != nullptr ? s.doc : "";
    try {
      v["default"] = nlohmann::json::parse(s.default_json);
    } catch (const nlohmann::json::parse_error&) {
      throw ConfigError(std::string("parameter table: default of '") + s.name + "' is not JSON: " + s.default_json);
    }
    props[s.name] = v;
  }
  return {{"$schema", "http://json-schema.org/draft-07/schema#"},
          {"type", "object"},
          {"additionalProperties", false},
          {"properties", props}};
}

Params Params::resolve(const ParamTable& table, const nlohmann::json& values, const std::string& where) {
  nlohmann::json given = values.is_null() ? nlohmann::json::object() : values;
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
  require_valid(params_schema(table), given, "parameters", where);
  Params p;
  for (const auto& s : table)
    p.values_[s.name] = given.contains(s.name) ? given[s.name] : nlohmann::json::parse(s.default_json);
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
  } catch (const nlohmann::json::parse_error&) {
    into[key] = text;
  }
}

}  // namespace inklearn
