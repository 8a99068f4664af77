#include "run_support.hpp"

#include <unistd.h>
#include <fstream>

#include "inklearn/core/errors.hpp"
#include "inklearn/core/json_schema.hpp"
#include "inklearn/glyph/package.hpp"

namespace inklearn::bench {
namespace fs = std::filesystem;

nlohmann::json patched_config(const fs::path& file, const std::vector<std::string>& patches) {
  nlohmann::json doc = read_json_file(file.string());
  for (const auto& p : patches) {
    const auto eq = p.find('=');
    if (eq == std::string::npos || p.empty() || p[0] != '/')
      throw ConfigError("--set '" + p + "': expected /json/pointer=value");
    nlohmann::json value;
    try {
      value = nlohmann::json::parse(p.substr(eq + 1));
    } catch (const nlohmann::json::parse_error&) {
      value = p.substr(eq + 1);
    }
    doc[nlohmann::json::json_pointer(p.substr(0, eq))] = value;
  }
  const fs::path dir = fs::absolute(file).parent_path();
  if (doc.contains("data"))
    for (const char* key : {"image", "stroke_data", "hanzi_dir"})
      if (doc["data"].contains(key) && fs::path(doc["data"][key].get<std::string>()).is_relative())
        doc["data"][key] = (dir / doc["data"][key].get<std::string>()).lexically_normal().string();
  return doc;
}

nlohmann::json on_character(nlohmann::json document, const fs::path& hanzi_dir, const std::string& hex) {
  document["data"] = {{"hanzi_dir", fs::absolute(hanzi_dir).string()}, {"character", hex}};
  return document;
}

PreparedRun prepare(const nlohmann::json& document) {
  const fs::path tmp = fs::temp_directory_path() / ("inklearn-bench-" + std::to_string(::getpid()) + ".json");
  {
    std::ofstream out(tmp);
    out << document.dump(2);
  }
  PreparedRun run;
  try {
    run.config = host::load_config(tmp);
  } catch (...) {
    fs::remove(tmp);
    throw;
  }
  fs::remove(tmp);
  const host::Pipeline& pipeline = host::find_pipeline(run.config.resolved.at("pipeline").get<std::string>());
  run.registry = host::make_registry({fs::path(INKLEARN_PLUGIN_DIR)});
  run.slots = host::resolve_slots(pipeline, run.config, *run.registry);
  run.plugins = host::character::resolve_plugins(run.config, run.slots, *run.registry);
  run.options = host::character::parse_options(run.config, run.plugins.regressor.id);
  return run;
}

fs::path installed_hanzi_dir() {
  const fs::path dir = glyph::package_dir();
  return fs::is_directory(dir) ? fs::canonical(dir) : fs::path();
}

std::vector<std::string> benchmark_characters() {
  const nlohmann::json study = read_json_file((fs::path(INKLEARN_SOURCE_DIR) / "configs/table2-60.json").string());
  std::vector<std::string> out;
  for (const auto& c : study.at("items")) out.push_back(glyph::hex_of(c.get<std::string>()));
  return out;
}

}  // namespace inklearn::bench
