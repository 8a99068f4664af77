#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "inklearn/core/errors.hpp"
#include "inklearn/core/json_schema.hpp"
#include "inklearn/host/config.hpp"
#include "inklearn/host/pipeline.hpp"
#include "inklearn/host/schemas.hpp"
#include "inklearn/host/study.hpp"
#include "scratch.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using namespace inklearn::host;

namespace {
const fs::path kConfigs = fs::path(INKLEARN_SOURCE_DIR) / "configs";

nlohmann::json cshape() {
  std::ifstream in(kConfigs / "lasa-cshape.json");
  return nlohmann::json::parse(in);
}

// Writes `doc` beside the example configs' layout (a temp folder) and loads it.
LoadedConfig load(const nlohmann::json& doc, const std::string& name = "probe") {
  const fs::path p = inklearn::test::scratch(name + ".json");
  std::ofstream(p) << doc.dump();
  return load_config(p);
}

bool has_lasa_plugins(const inklearn::PluginRegistry& r) {
  return r.contains("gmm") && r.contains("gmr") && r.contains("dmp");
}
}  // namespace

TEST_CASE("config: every example config validates, and its plugins resolve when built") {
  const auto registry = make_registry({});
  int count = 0;
  for (const auto& entry : fs::directory_iterator(kConfigs)) {
    if (entry.path().extension() != ".json" || inklearn::host::study::is_study_file(entry.path()))
      continue;  // studies: e2e
    INFO(entry.path());
    LoadedConfig c = load_config(entry.path());
    CHECK(c.resolved.at("schema_version") == kConfigSchemaVersion);
    const Pipeline& p = find_pipeline(c.resolved.at("pipeline"));
    if (has_lasa_plugins(*registry)) {
      const auto slots = resolve_slots(p, c, *registry);
      std::size_t expected = 0;  // every required slot, and the optional ones the config names
      for (const auto& spec : p.slots()) expected += !spec.optional || c.resolved.contains(spec.key) ? 1 : 0;
      CHECK(slots.size() == expected);
      CHECK(inklearn::validate_against_schema(schema("config"), c.resolved).empty());  // still a valid config
    }
    ++count;
  }
  CHECK(count >= 3);
  if (!has_lasa_plugins(*registry))
    WARN("plugin checks SKIPPED: gmm, gmr, dmp are not built in " INKLEARN_TEST_PLUGIN_DIR);
}

TEST_CASE("config: defaults are filled from the schema, including the pipeline's branch") {
  nlohmann::json doc = {{"schema_version", 1},
                        {"pipeline", "lasa"},
                        {"data", {{"shapes", {"CShape"}}}},
                        {"mixture", {{"plugin", "gmm"}}},
                        {"regressor", {{"plugin", "gmr"}}},
                        {"primitive", {{"plugin", "dmp"}}}};
  const LoadedConfig odd = load(doc, "my config (2)");
  CHECK(odd.resolved["name"] == "my-config--2-");  // the file stem, fitted to the name pattern
  const LoadedConfig c = load(doc, "minimal");
  CHECK(c.resolved["name"] == "minimal");
  CHECK(c.resolved["seed"] == 1);
  CHECK(c.resolved["plugin_paths"] == nlohmann::json::array());
  CHECK(c.resolved["mixture"]["params"] == nlohmann::json::object());
  CHECK(c.resolved["lasa"]["steps"] == 1000);
  CHECK(c.resolved["lasa"]["time"] == "normalised");
  CHECK(c.resolved["lasa"]["generalise"]["start_offset"] == "auto");
  CHECK(c.resolved["lasa"]["generalise"]["time_scale"] == 1.0);
  CHECK(c.resolved["outputs"]["figure"] == true);
  CHECK(c.resolved["outputs"]["figure_size"] == nlohmann::json({800, 700}));
  CHECK(c.document.count("lasa") == 0);  // the document itself is untouched
}

TEST_CASE("config: plugin_paths are relative to the config file and come before --plugin-path") {
  auto doc = cshape();
  doc["plugin_paths"] = {"my/plugins", "/abs/plugins"};
  const LoadedConfig c = load(doc, "paths");
  const auto dirs = plugin_dirs(c, {fs::path("/cli/plugins")});
  REQUIRE(dirs.size() == 3);
  CHECK(dirs[0] == c.dir / "my" / "plugins");
  CHECK(dirs[1] == fs::path("/abs/plugins"));
  CHECK(dirs[2] == fs::path("/cli/plugins"));
}

TEST_CASE("config: a typo'd key, a wrong type and an out-of-range value name their JSON pointer") {
  auto typo = cshape();
  typo["lasa"]["generalise"]["start_ofset"] = {1, 2};
  CHECK_THROWS_WITH(load(typo), Contains("/lasa/generalise/start_ofset: unknown key 'start_ofset'"));
  auto top_typo = cshape();
  top_typo["sede"] = 3;
  CHECK_THROWS_WITH(load(top_typo), Contains("/sede: unknown key"));
  auto type = cshape();
  type["lasa"]["steps"] = "many";
  CHECK_THROWS_WITH(load(type), Contains("/lasa/steps: Value type not permitted by 'type'"));
  auto range = cshape();
  range["lasa"]["steps"] = 3;
  CHECK_THROWS_WITH(load(range), Contains("/lasa/steps: Expected number greater than or equal to 10"));
  auto version = cshape();
  version["schema_version"] = 2;
  CHECK_THROWS_WITH(load(version), Contains("/schema_version"));
  auto shapes = cshape();
  shapes["data"].erase("shapes");
  CHECK_THROWS_WITH(load(shapes), Contains("/data") && Contains("shapes"));
  auto pipeline = cshape();
  pipeline["pipeline"] = "lasso";
  CHECK_THROWS_WITH(load(pipeline), Contains("/pipeline"));
}

TEST_CASE("config: unknown plugins, wrong kinds and bad plugin params are rejected at their pointer") {
  const auto registry = make_registry({});
  const Pipeline& lasa = find_pipeline("lasa");
  auto unknown = cshape();
  unknown["mixture"]["plugin"] = "gmx";
  LoadedConfig c = load(unknown);
  CHECK_THROWS_WITH(resolve_slots(lasa, c, *registry),
                    Contains("/mixture/plugin: unknown plugin 'gmx'; loaded plugins:"));
  if (!has_lasa_plugins(*registry)) {
    WARN("SKIPPED kind/params checks: gmm, gmr, dmp are not built in " INKLEARN_TEST_PLUGIN_DIR);
    return;
  }
  auto kind = cshape();
  kind["mixture"]["plugin"] = "dmp";
  c = load(kind);
  CHECK_THROWS_WITH(resolve_slots(lasa, c, *registry),
                    Contains("/mixture/plugin: plugin 'dmp' is a movement-primitive"));
  auto param = cshape();
  param["mixture"]["params"]["tolx"] = 1e-3;
  c = load(param);
  CHECK_THROWS_WITH(resolve_slots(lasa, c, *registry), Contains("/mixture/params/tolx: unknown parameter 'tolx'"));
  auto param_range = cshape();
  param_range["primitive"]["params"]["n_basis"] = 0;
  c = load(param_range);
  CHECK_THROWS_WITH(resolve_slots(lasa, c, *registry), Contains("/primitive/params/n_basis"));
  c = load(cshape());
  resolve_slots(lasa, c, *registry);
  CHECK(c.resolved["mixture"]["params"].contains("max_iter"));  // plugin defaults filled in
}

TEST_CASE("schemas: every embedded schema parses and unknown names are listed") {
  for (const auto& name : {"config", "fit-result", "lasa-metrics", "lasa-summary", "resolved-config",
                           "character-summary", "character-metrics", "character-stroke"}) {
    INFO(name);
    CHECK(has_schema(name));
    CHECK(schema(name).at("$schema") == "http://json-schema.org/draft-07/schema#");
  }
  CHECK_THROWS_WITH(schema("nope"), Contains("unknown schema 'nope'") && Contains("fit-result"));
  CHECK_THROWS_WITH(find_pipeline("nope"),
                    Contains("/pipeline: unknown pipeline 'nope'; known pipelines: character lasa"));
}
