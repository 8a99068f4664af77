#pragma once
// The plugins a conformance suite runs against: every plugin of the folder named by
// $INKLEARN_CONFORMANCE_PLUGIN_DIR (an out-of-tree plugin's build folder), else the build's plugin
// folder. Plugins are discovered at run time, so a new plugin is covered by dropping it in.
#include <cstdlib>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "inklearn/core/loader.hpp"

namespace inklearn::conformance {

inline const PluginRegistry& registry() {
  static PluginRegistry reg;
  static const bool loaded = [] {
    const char* env = std::getenv("INKLEARN_CONFORMANCE_PLUGIN_DIR");
    reg.add_directory(env != nullptr && *env != '\0' ? env : INKLEARN_TEST_PLUGIN_DIR);
    return true;
  }();
  REQUIRE(loaded);
  return reg;
}

/// The ids of every plugin of `kind` in the folder.
inline std::vector<std::string> plugins_of(PluginKind kind) {
  std::vector<std::string> ids;
  for (const auto& p : registry().plugins())
    if (p.descriptor->kind == kind) ids.emplace_back(p.descriptor->id);
  return ids;
}

}  // namespace inklearn::conformance
