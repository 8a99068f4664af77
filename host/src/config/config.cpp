#include "inklearn/host/config.hpp"

#include <cctype>

#include "inklearn/core/errors.hpp"
#include "inklearn/core/json_schema.hpp"
#include "inklearn/host/schemas.hpp"

namespace inklearn::host {
namespace {

const nlohmann::json& follow_ref(const nlohmann::json& root, const nlohmann::json& node) {
  if (!node.is_object() || !node.contains("$ref")) return node;
  const std::string ref = node["$ref"].get<std::string>();
  if (ref.rfind("#", 0) != 0) throw ConfigError("schema: only local $ref is supported, not '" + ref + "'");
  return follow_ref(root, root.at(nlohmann::json::json_pointer(ref.substr(1))));
}

// Every sub-schema that applies to `doc` at this level: the node, its $ref target, its allOf
// members, and the `then` of each `if` that `doc` satisfies (recursively).
void applicable(const nlohmann::json& root, const nlohmann::json& node, const nlohmann::json& doc,
                std::vector<const nlohmann::json*>& out) {
  const nlohmann::json& s = follow_ref(root, node);
  if (!s.is_object()) return;
  out.push_back(&s);
  if (s.contains("allOf"))
    for (const auto& member : s["allOf"]) applicable(root, member, doc, out);
  if (s.contains("if") && s.contains("then")) {
    nlohmann::json probe = s["if"];
    if (root.contains("definitions")) probe["definitions"] = root["definitions"];
    if (validate_against_schema(probe, doc).empty()) applicable(root, s["then"], doc, out);
  }
}

nlohmann::json fill(const nlohmann::json& root, const nlohmann::json& node, const nlohmann::json& doc) {
  if (!doc.is_object()) return doc;
  std::vector<const nlohmann::json*> schemas;
  applicable(root, node, doc, schemas);
  nlohmann::json out = doc;
  for (const auto* s : schemas) {
    if (!s->contains("properties")) continue;
    for (const auto& [key, prop_node] : (*s)["properties"].items()) {
      // A "default" beside a "$ref" (an annotation, ignored by validation) wins over the target's.
      const nlohmann::json& prop = prop_node.contains("default") ? prop_node : follow_ref(root, prop_node);
      if (!out.contains(key) && prop.is_object() && prop.contains("default")) out[key] = prop["default"];
      if (out.contains(key)) out[key] = fill(root, prop_node, out[key]);
    }
  }
  return out;
}

}  // namespace

nlohmann::json with_schema_defaults(const nlohmann::json& schema, const nlohmann::json& document) {
  return fill(schema, schema, document);
}

LoadedConfig load_config(const std::filesystem::path& file) {
  LoadedConfig c;
  c.file = std::filesystem::absolute(file).lexically_normal();
  c.dir = c.file.parent_path();
  c.document = read_json_file(c.file.string());
  const nlohmann::json& schema = host::schema("config");
  require_valid(schema, c.document, c.file.string() + ": config");
  c.resolved = with_schema_defaults(schema, c.document);
  if (!c.resolved.contains("name")) {  // the file stem, made to fit the name pattern
    std::string name = c.file.stem().string();
    for (char& ch : name)
      if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '.' && ch != '_' && ch != '-') ch = '-';
    if (name.empty() || !std::isalnum(static_cast<unsigned char>(name.front()))) name = "run" + name;
    c.resolved["name"] = name.substr(0, 80);
  }
  return c;
}

}  // namespace inklearn::host
