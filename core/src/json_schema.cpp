#include "inklearn/core/json_schema.hpp"

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <set>
#include <sstream>
#include <vector>

#include <valijson/adapters/nlohmann_json_adapter.hpp>
#include <valijson/schema.hpp>
#include <valijson/schema_parser.hpp>
#include <valijson/validation_results.hpp>
#include <valijson/validator.hpp>

#include "compiled_schema.hpp"
#include "inklearn/core/errors.hpp"

namespace inklearn {
namespace {

// valijson reports a path as {"<root>", "[key]", "[0]", ...}; turn it into an RFC 6901 pointer.
std::string to_pointer(const std::vector<std::string>& context) {
  std::string out;
  for (const auto& part : context) {
    if (part == "<root>") continue;
    std::string token = part;
    if (token.size() >= 2 && token.front() == '[' && token.back() == ']') token = token.substr(1, token.size() - 2);
    if (token.size() >= 2 && token.front() == '"' && token.back() == '"') token = token.substr(1, token.size() - 2);
    std::string escaped;
    for (char ch : token) {
      if (ch == '~')
        escaped += "~0";
      else if (ch == '/')
        escaped += "~1";
      else
        escaped += ch;
    }
    out += "/" + escaped;
  }
  return out;
}

// valijson also reports every enclosing schema that failed because of a nested violation
// ("Failed to validate against schema associated with property name 'x'"); those add no
// information, so only the violations themselves are listed.
bool is_enclosing_failure(const std::string& message) {
  for (const char* prefix :
       {"Failed to validate against schema associated with property name",
        "Failed to validate against schema associated with item", "Failed to validate against a conditional schema",
        "Failed to validate against child schema", "Failed to validate item #"})
    if (message.rfind(prefix, 0) == 0) return true;
  return false;
}

// "Object contains a property that could not be validated ...: 'sede'." -> pointer /sede.
SchemaViolation readable(SchemaViolation v) {
  const std::string marker = "could not be validated using 'properties' or 'additionalProperties' constraints: '";
  const auto at = v.message.find(marker);
  if (at != std::string::npos) {
    const std::string key = v.message.substr(at + marker.size(), v.message.rfind('\'') - at - marker.size());
    v.pointer += "/" + key;
    v.message = "unknown key '" + key + "' (not allowed here: check the spelling)";
  }
  return v;
}

// The schema node that describes the document value at `pointer`, following properties, items
// and local $refs (null where the path goes through anything else, e.g. a oneOf of objects).
const nlohmann::json* schema_at(const nlohmann::json& root, const std::string& pointer) {
  const auto resolve = [&root](const nlohmann::json* node) {
    for (int hops = 0; node != nullptr && node->is_object() && node->contains("$ref") && hops < 16; ++hops) {
      const std::string ref = (*node)["$ref"].is_string() ? (*node)["$ref"].get<std::string>() : "";
      if (ref.rfind("#", 0) != 0) return static_cast<const nlohmann::json*>(nullptr);
      try {
        node = &root.at(nlohmann::json::json_pointer(ref.substr(1)));
      } catch (const nlohmann::json::exception&) {
        return static_cast<const nlohmann::json*>(nullptr);
      }
    }
    return node;
  };
  const nlohmann::json* node = resolve(&root);
  std::size_t at = 0;
  while (node != nullptr && at < pointer.size()) {
    const std::size_t next = pointer.find('/', at + 1);
    std::string token = pointer.substr(at + 1, next == std::string::npos ? std::string::npos : next - at - 1);
    for (std::size_t i; (i = token.find("~1")) != std::string::npos;) token.replace(i, 2, "/");
    for (std::size_t i; (i = token.find("~0")) != std::string::npos;) token.replace(i, 2, "~");
    at = next == std::string::npos ? pointer.size() : next;
    if (!node->is_object()) return nullptr;
    if (node->contains("properties") && (*node)["properties"].contains(token))
      node = resolve(&(*node)["properties"][token]);
    else if (node->contains("items") && (*node)["items"].is_object())
      node = resolve(&(*node)["items"]);
    else if (node->contains("additionalProperties") && (*node)["additionalProperties"].is_object())
      node = resolve(&(*node)["additionalProperties"]);
    else
      return nullptr;
  }
  return node;
}

// The values an enum at `node` allows: its "enum", or the "enum"s and "const"s of its oneOf /
// anyOf alternatives.
std::vector<nlohmann::json> allowed_values(const nlohmann::json& node) {
  std::vector<nlohmann::json> out;
  if (!node.is_object()) return out;
  if (node.contains("enum") && node["enum"].is_array())
    for (const auto& v : node["enum"]) out.push_back(v);
  for (const char* key : {"oneOf", "anyOf"})
    if (node.contains(key) && node[key].is_array())
      for (const auto& alternative : node[key]) {
        if (alternative.is_object() && alternative.contains("const")) out.push_back(alternative["const"]);
        for (const auto& v : allowed_values(alternative)) out.push_back(v);
      }
  return out;
}

// "Failed to match against any enum values." with what was given and what is allowed.
SchemaViolation with_allowed_values(SchemaViolation v, const nlohmann::json& schema, const nlohmann::json& document) {
  if (v.message.rfind("Failed to match against any enum values", 0) != 0) return v;
  const nlohmann::json* node = schema_at(schema, v.pointer);
  if (node == nullptr) return v;
  const std::vector<nlohmann::json> allowed = allowed_values(*node);
  if (allowed.empty()) return v;
  std::ostringstream msg;
  msg << "must be one of ";
  for (std::size_t i = 0; i < allowed.size(); ++i) msg << (i == 0 ? "" : ", ") << allowed[i].dump();
  try {
    msg << "; got " << document.at(nlohmann::json::json_pointer(v.pointer)).dump();
  } catch (const nlohmann::json::exception&) {}
  v.message = msg.str();
  return v;
}

// Whether the value is an integer above 2^63 - 1: valijson reads those as signed 64-bit numbers,
// so they fail "minimum" checks as if negative.
bool huge_integer(const nlohmann::json& value) {
  return value.is_number_unsigned() &&
         value.get<std::uint64_t>() > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max());
}

}  // namespace

CompiledSchema::CompiledSchema(const nlohmann::json& schema)
    : schema_(std::make_unique<valijson::Schema>()), source_(schema) {
  valijson::SchemaParser parser;
  valijson::adapters::NlohmannJsonAdapter schema_adapter(schema);
  try {
    parser.populateSchema(schema_adapter, *schema_);
  } catch (const std::exception& e) {
    throw ConfigError(std::string("invalid JSON Schema: ") + e.what());
  }
}

CompiledSchema::~CompiledSchema() = default;

std::vector<SchemaViolation> CompiledSchema::validate(const nlohmann::json& document) const {
  valijson::Validator validator;
  valijson::ValidationResults results;
  valijson::adapters::NlohmannJsonAdapter doc_adapter(document);
  std::vector<SchemaViolation> out;
  if (!validator.validate(*schema_, doc_adapter, &results)) {
    valijson::ValidationResults::Error error;
    std::vector<SchemaViolation> enclosing;
    while (results.popError(error)) {
      SchemaViolation v{to_pointer(error.context), error.description};
      (is_enclosing_failure(v.message) ? enclosing : out)
          .push_back(with_allowed_values(readable(std::move(v)), source_, document));
    }
    if (out.empty()) out = std::move(enclosing);  // never report "valid" for an invalid document
    // valijson reports a value once per schema that checks it (e.g. a property and the oneOf
    // around it): the same line twice says nothing more.
    std::vector<SchemaViolation> unique;
    for (SchemaViolation& v : out)
      if (std::none_of(unique.begin(), unique.end(),
                       [&](const SchemaViolation& u) { return u.pointer == v.pointer && u.message == v.message; }))
        unique.push_back(std::move(v));
    out = std::move(unique);
    for (SchemaViolation& v : out) {
      const nlohmann::json::json_pointer at(v.pointer);
      if (document.contains(at) && huge_integer(document.at(at)))
        v.message = "the integer " + document.at(at).dump() + " is too large (at most 9223372036854775807)";
    }
  }
  // Most specific (deepest pointer) first.
  std::stable_sort(out.begin(), out.end(), [](const SchemaViolation& a, const SchemaViolation& b) {
    return a.pointer.size() > b.pointer.size();
  });
  return out;
}

void throw_if_invalid(const std::vector<SchemaViolation>& violations, const std::string& what,
                      const std::string& pointer_prefix) {
  if (violations.empty()) return;
  std::ostringstream msg;
  msg << what << " is invalid:";
  for (const auto& v : violations) {
    const std::string ptr = pointer_prefix + v.pointer;
    msg << "\n  " << (ptr.empty() ? "/" : ptr) << ": " << v.message;
  }
  throw ConfigError(msg.str());
}

namespace {

// Schemas parsed so far, by content: a study checks each of its run configs (28 722 for the whole
// hanzi set) against the same config schema, and parsing it costs far more than hashing and
// comparing it.
std::shared_ptr<const CompiledSchema> compiled(const nlohmann::json& schema) {
  static SharedCache<nlohmann::json, CompiledSchema> cache(64);
  return cache.get(schema, [&] { return std::make_shared<const CompiledSchema>(schema); });
}

}  // namespace

std::vector<SchemaViolation> validate_against_schema(const nlohmann::json& schema_json,
                                                     const nlohmann::json& document) {
  return compiled(schema_json)->validate(document);
}

void require_valid(const nlohmann::json& schema, const nlohmann::json& document, const std::string& what,
                   const std::string& pointer_prefix) {
  throw_if_invalid(validate_against_schema(schema, document), what, pointer_prefix);
}

nlohmann::json read_json_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw ConfigError(path + ": is a folder, not a JSON file");
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open file (does it exist and is it readable?)");
  // JSON lets an object repeat a key and nlohmann keeps the last one silently; a config saying
  // "seed" twice is ambiguous, so it is refused, naming the key and the keys of its parents.
  std::vector<std::set<std::string>> seen;
  std::vector<std::string> parents;
  const auto refuse_duplicates = [&](int, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
    using Event = nlohmann::json::parse_event_t;
    if (event == Event::object_start) {
      seen.emplace_back();
      parents.emplace_back();
    } else if (event == Event::object_end) {
      seen.pop_back();
      parents.pop_back();
    } else if (event == Event::key) {
      const std::string key = parsed.get<std::string>();
      if (!seen.back().insert(key).second) {
        std::string where;
        for (std::size_t i = 0; i + 1 < parents.size(); ++i) where += "/" + parents[i];
        throw ConfigError(path + ": not valid JSON for inklearn: the key \"" + key +
                          "\" appears twice in the object at " +
                          (where.empty() ? std::string("the top level") : where) + "; keep one");
      }
      parents.back() = key;
    }
    return true;
  };
  try {
    return nlohmann::json::parse(in, refuse_duplicates, true, /*ignore_comments=*/false);
  } catch (const nlohmann::json::exception& e) {
    throw ConfigError(path + ": not valid JSON: " + e.what());
  }
}

}  // namespace inklearn
