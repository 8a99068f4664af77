#pragma once
/// \file plugins.hpp
/// The build's plugin libraries, for unit tests made with inklearn_add_test (which defines
/// INKLEARN_TEST_PLUGIN_DIR, the build's plugin folder).
#include <filesystem>
#include <initializer_list>
#include <memory>
#include <string>

#include "inklearn/core/loader.hpp"

namespace inklearn::test {

/// The plugin library `name` of the build: INKLEARN_TEST_PLUGIN_DIR/inklearn_plugin_<name>.so.
inline std::filesystem::path plugin_file(const std::string& name) {
  return std::filesystem::path(INKLEARN_TEST_PLUGIN_DIR) / ("inklearn_plugin_" + name + ".so");
}

/// A registry holding these plugin libraries of the build. \throws PluginLoadError as load_file.
inline std::unique_ptr<PluginRegistry> registry_of(std::initializer_list<const char*> names) {
  auto registry = std::make_unique<PluginRegistry>();
  for (const char* name : names) registry->load_file(plugin_file(name));
  return registry;
}

}  // namespace inklearn::test
