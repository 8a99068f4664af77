// The table of pipelines a study can run (see adapter.hpp).
#include "study/adapter.hpp"

#include <memory>

#include "inklearn/core/errors.hpp"

namespace inklearn::host::study {

const PipelineAdapter& find_adapter(const std::string& pipeline, const std::string& where) {
  static const std::vector<std::unique_ptr<PipelineAdapter>> adapters = [] {
    std::vector<std::unique_ptr<PipelineAdapter>> v;
    v.push_back(make_lasa_adapter());
    v.push_back(make_character_adapter());
    return v;
  }();
  std::string known;
  for (const auto& a : adapters) {
    if (a->pipeline() == pipeline) return *a;
    known += " " + a->pipeline();
  }
  throw ConfigError(where + ": pipeline '" + pipeline + "' cannot run in a study yet; study pipelines:" + known);
}

}  // namespace inklearn::host::study
