// The table of built-in pipelines. To add one: write src/pipelines/<name>.cpp with a
// make_<name>_pipeline() factory, declare it in registry.hpp, add it below, and add the
// pipeline's branch to schemas/config.schema.json.
#include <algorithm>

#include "inklearn/core/errors.hpp"
#include "pipelines/registry.hpp"

namespace inklearn::host {
namespace {

const std::vector<std::unique_ptr<Pipeline>>& all_pipelines() {
  static const std::vector<std::unique_ptr<Pipeline>> pipelines = [] {
    std::vector<std::unique_ptr<Pipeline>> v;
    v.push_back(make_lasa_pipeline());
    v.push_back(make_character_pipeline());
    return v;
  }();
  return pipelines;
}

}  // namespace

std::vector<std::string> pipeline_names() {
  std::vector<std::string> names;
  for (const auto& p : all_pipelines()) names.push_back(p->name());
  std::sort(names.begin(), names.end());
  return names;
}

const Pipeline& find_pipeline(const std::string& name) {
  for (const auto& p : all_pipelines())
    if (p->name() == name) return *p;
  std::string known;
  for (const auto& n : pipeline_names()) known += " " + n;
  throw ConfigError("/pipeline: unknown pipeline '" + name + "'; known pipelines:" + known);
}

}  // namespace inklearn::host
