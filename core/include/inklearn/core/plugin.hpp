#pragma once
/// \file plugin.hpp
/// The plugin ABI: the plain descriptor every plugin exports, the common base class and the
/// export macro. The descriptor is a POD read before any C++ call: the host checks
/// `abi_version` first and refuses a mismatch without touching anything else.
///
/// Versioning: kAbiVersion changes on ANY change to the descriptor, ParamSpec, the kinds/*.hpp
/// interfaces or the value types (types.hpp, mixture.hpp). The exported symbol carries the
/// ABI generation in its name, so future hosts can still recognise (and refuse) old plugins.
#include <cstdint>
#include <memory>
#include <string>

#include "inklearn/core/export.hpp"
#include "inklearn/core/params.hpp"

namespace inklearn {

/// 2: the executor kind (kinds/executor.hpp) was added.
/// 3: the headers compile with clang too (the attribute order of rethrow_as_core_error); no
///    layout changed, but a plugin built against 2 is refused like any other mismatch.
inline constexpr std::uint32_t kAbiVersion = 3;
inline constexpr const char* kManifestSymbol = "inklearn_plugin_manifest_v1";

/// The kinds of plugin slot a pipeline has.
enum class PluginKind : std::uint32_t {
  kMixtureModel = 1,
  kRegressor = 2,
  kMovementPrimitive = 3,
  kStrokeExtractor = 4,
  kRenderer = 5,
  kMetric = 6,
  kExecutor = 7,
};

/// "mixture-model", "regressor", "movement-primitive", "stroke-extractor", "renderer", "metric",
/// "executor" (or "unknown").
INKLEARN_CORE_EXPORT const char* kind_name(PluginKind kind);

/// Compiler, language level and Eigen layout settings the code was built with. Plugins embed
/// theirs in the descriptor; the host refuses a plugin whose build id differs from core's,
/// because Eigen objects cross the boundary.
#define INKLEARN_STRINGIFY_IMPL(x) #x
#define INKLEARN_STRINGIFY(x) INKLEARN_STRINGIFY_IMPL(x)
#define INKLEARN_BUILD_ID                                                                                              \
  ("gcc " __VERSION__                                                                                                  \
   "; c++ " INKLEARN_STRINGIFY(__cplusplus) "; eigen " INKLEARN_STRINGIFY(EIGEN_WORLD_VERSION) "." INKLEARN_STRINGIFY( \
       EIGEN_MAJOR_VERSION) "." INKLEARN_STRINGIFY(EIGEN_MINOR_VERSION) "; align " INKLEARN_STRINGIFY(EIGEN_MAX_ALIGN_BYTES))

/// The build id of libinklearn_core itself.
INKLEARN_CORE_EXPORT const char* core_build_id();

class Plugin;

/// The plain descriptor. Field order is fixed: abi_version first, always.
struct PluginDescriptor {
  std::uint32_t abi_version;  ///< must equal kAbiVersion
  PluginKind kind;            ///< which slot it fills
  const char* id;             ///< unique id used in configs, e.g. "gmm"
  const char* version;        ///< the plugin's semantic version, recorded in every result
  const char* summary;        ///< one line for `inklearn plugins`
  const char* build_id;       ///< INKLEARN_BUILD_ID of the plugin's build
  const ParamSpec* params;    ///< parameter table (may be nullptr when n_params == 0)
  std::size_t n_params;
  /// Creates an instance from validated parameters (defaults filled). May throw.
  Plugin* (*create)(const Params& params);
};

/// What a plugin library exports: one or more descriptors (a library may hold several related
/// plugins, e.g. a family of image metrics sharing code). Read before any C++ call.
struct PluginManifest {
  std::uint32_t abi_version;               ///< must equal kAbiVersion; checked first
  std::uint32_t count;                     ///< number of descriptors
  const PluginDescriptor* const* plugins;  ///< `count` descriptors
};

using ManifestFunction = const PluginManifest*();

/// Base of every plugin instance. Instances are created by the loader and handed out as
/// shared_ptr whose deleter keeps the plugin library mapped.
class INKLEARN_CORE_EXPORT Plugin {
 public:
  virtual ~Plugin();
  Plugin() = default;
  Plugin(const Plugin&) = delete;
  Plugin& operator=(const Plugin&) = delete;
  virtual PluginKind kind() const = 0;
  /// The instance's own descriptor (set by the loader).
  const PluginDescriptor* descriptor() const { return descriptor_; }
  /// "id@version" or "?" before the loader set it.
  std::string label() const;

 private:
  friend class PluginRegistry;
  friend struct PluginAccess;
  const PluginDescriptor* descriptor_ = nullptr;
};

/// Runs `body`, turning any exception into a core error type that carries the plugin's label and
/// message (the exception firewall at every plugin entry point, see docs/architecture.md).
template <class F>
decltype(auto) plugin_firewall(const Plugin& plugin, const char* entry, F&& body);

[[noreturn]] INKLEARN_CORE_EXPORT void rethrow_as_core_error(const Plugin& plugin, const char* entry);

template <class F>
decltype(auto) plugin_firewall(const Plugin& plugin, const char* entry, F&& body) {
  try {
    return body();
  } catch (...) {
    rethrow_as_core_error(plugin, entry);
  }
}

}  // namespace inklearn

/// Exports the plugins of a library: `INKLEARN_PLUGINS(&descriptor_a, &descriptor_b)`, each a
/// `const inklearn::PluginDescriptor` with static storage. Use exactly once per plugin library.
#define INKLEARN_PLUGINS(...)                                                                                         \
  extern "C" __attribute__((visibility("default"))) const ::inklearn::PluginManifest* inklearn_plugin_manifest_v1() { \
    static const ::inklearn::PluginDescriptor* const inklearn_list[] = {__VA_ARGS__};                                 \
    static const ::inklearn::PluginManifest inklearn_manifest{                                                        \
        ::inklearn::kAbiVersion, static_cast<std::uint32_t>(sizeof(inklearn_list) / sizeof(inklearn_list[0])),        \
        inklearn_list};                                                                                               \
    return &inklearn_manifest;                                                                                        \
  }
/// Exports a library holding a single plugin.
#define INKLEARN_PLUGIN(descriptor_object) INKLEARN_PLUGINS(&(descriptor_object))
