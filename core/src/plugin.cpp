#include "inklearn/core/plugin.hpp"

#include <exception>
#include <new>

#include <Eigen/Core>

#include "inklearn/core/errors.hpp"

namespace inklearn {

const char* kind_name(PluginKind kind) {
  switch (kind) {
    case PluginKind::kMixtureModel:
      return "mixture-model";
    case PluginKind::kRegressor:
      return "regressor";
    case PluginKind::kMovementPrimitive:
      return "movement-primitive";
    case PluginKind::kStrokeExtractor:
      return "stroke-extractor";
    case PluginKind::kRenderer:
      return "renderer";
    case PluginKind::kMetric:
      return "metric";
    case PluginKind::kExecutor:
      return "executor";
  }
  return "unknown";
}

const char* core_build_id() { return INKLEARN_BUILD_ID; }

Plugin::~Plugin() = default;

std::string Plugin::label() const {
  if (descriptor_ == nullptr) return "?";
  return std::string(descriptor_->id) + "@" + descriptor_->version;
}

void rethrow_as_core_error(const Plugin& plugin, const char* entry) {
  const std::string where = "plugin '" + plugin.label() + "' " + entry + ": ";
  // The exception object may belong to the plugin library; copy its message into core-owned
  // types here, while the library is certainly still mapped.
  try {
    throw;
  } catch (const ConfigError& e) {
    throw ConfigError(where + e.what());
  } catch (const DataError& e) {
    throw DataError(where + e.what());
  } catch (const AlgorithmError& e) {
    throw AlgorithmError(where + e.what());
  } catch (const PluginLoadError& e) {
    throw PluginLoadError(where + e.what());
  } catch (const Error& e) {
    throw Error(where + e.what());
  } catch (const std::bad_alloc&) {
    throw AlgorithmError(where + "out of memory");
  } catch (const std::exception& e) {
    throw AlgorithmError(where + e.what());
  } catch (...) {
    throw AlgorithmError(where + "threw a non-standard exception");
  }
}

}  // namespace inklearn
