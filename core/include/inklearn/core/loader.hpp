#pragma once
/// \file loader.hpp
/// Finding, loading and instantiating plugins. The implementation is the only code that
/// includes Boost.DLL; nothing of it shows here.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "inklearn/core/export.hpp"
#include "inklearn/core/plugin.hpp"

namespace inklearn {

/// A plugin library that loaded and passed the checks.
struct PluginInfo {
  std::string path;                              ///< library file it came from
  const PluginDescriptor* descriptor = nullptr;  ///< valid while the registry lives
};

/// A file that looked like a plugin (name inklearn_plugin_*.so) but was refused, and why.
struct RejectedPlugin {
  std::string path;
  std::string reason;
};

/// Holds loaded plugin libraries. Instances it creates keep their library mapped even after
/// the registry is gone.
class INKLEARN_CORE_EXPORT PluginRegistry {
 public:
  PluginRegistry();
  ~PluginRegistry();
  PluginRegistry(const PluginRegistry&) = delete;
  PluginRegistry& operator=(const PluginRegistry&) = delete;

  /// The default search path: the plugin folder next to the running program
  /// (`<exe>/../lib/inklearn/plugins`), then each folder of $INKLEARN_PLUGIN_PATH (':'-separated).
  static std::vector<std::filesystem::path> default_search_path();

  /// Loads every `inklearn_plugin_*.so` in `dir` (not recursive). Files that fail are recorded in
  /// rejected() and do not stop the scan. A missing folder is recorded as rejected too. The
  /// crash probe (see load_file) loads the folder's files in one forked child, not one each.
  /// A second plugin with an id already loaded is rejected, naming both files.
  void add_directory(const std::filesystem::path& dir);
  /// Loads one plugin library (all the plugins it holds), after loading it in a forked child
  /// first: a library that crashes or exits while it loads takes down only the child.
  /// \throws PluginLoadError naming the file, the reason and a fix.
  void load_file(const std::filesystem::path& file);

  const std::vector<PluginInfo>& plugins() const { return plugins_; }
  const std::vector<RejectedPlugin>& rejected() const { return rejected_; }
  /// \throws PluginLoadError "unknown plugin 'x'" listing the known ids (and rejected files).
  const PluginInfo& get(const std::string& id) const;
  bool contains(const std::string& id) const;

  /// Creates plugin `id` for a slot of `kind`, validating `params` against its table.
  /// \param where JSON pointer of the params object in the config (for error messages).
  /// \throws PluginLoadError (unknown id, wrong kind, factory threw), ConfigError (bad params).
  std::shared_ptr<Plugin> create(const std::string& id, PluginKind kind, const nlohmann::json& params,
                                 const std::string& where = "") const;

  /// Typed convenience: `registry.create_as<MixtureModel>("gmm", params)`.
  template <class T>
  std::shared_ptr<T> create_as(const std::string& id, const nlohmann::json& params,
                               const std::string& where = "") const {
    return std::static_pointer_cast<T>(create(id, kind_of<T>(), params, where));
  }

 private:
  template <class T>
  static PluginKind kind_of();
  struct Library;
  std::vector<std::shared_ptr<Library>> libraries_;
  std::vector<PluginInfo> plugins_;
  std::vector<RejectedPlugin> rejected_;
};

}  // namespace inklearn

#include "inklearn/core/kinds/executor.hpp"
#include "inklearn/core/kinds/metric.hpp"
#include "inklearn/core/kinds/mixture_model.hpp"
#include "inklearn/core/kinds/movement_primitive.hpp"
#include "inklearn/core/kinds/regressor.hpp"
#include "inklearn/core/kinds/renderer.hpp"
#include "inklearn/core/kinds/stroke_extractor.hpp"

template <class T>
inklearn::PluginKind inklearn::PluginRegistry::kind_of() {
  if constexpr (std::is_same_v<T, MixtureModel>)
    return PluginKind::kMixtureModel;
  else if constexpr (std::is_same_v<T, Regressor>)
    return PluginKind::kRegressor;
  else if constexpr (std::is_same_v<T, MovementPrimitive>)
    return PluginKind::kMovementPrimitive;
  else if constexpr (std::is_same_v<T, StrokeExtractor>)
    return PluginKind::kStrokeExtractor;
  else if constexpr (std::is_same_v<T, Renderer>)
    return PluginKind::kRenderer;
  else if constexpr (std::is_same_v<T, Metric>)
    return PluginKind::kMetric;
  else if constexpr (std::is_same_v<T, Executor>)
    return PluginKind::kExecutor;
  else
    static_assert(sizeof(T) == 0, "not a plugin kind");
}
