#pragma once
// The checks a plugin library's manifest and parameter tables must pass before the host uses any
// of them (docs/reliability.md). Private to core, exported only for its tests and the fuzz target
// tests/fuzz/fuzz_manifest.cpp; not part of the plugin ABI.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "inklearn/core/export.hpp"
#include "inklearn/core/loader.hpp"
#include "inklearn/core/params.hpp"
#include "inklearn/core/plugin.hpp"

namespace inklearn {

/// Limits on what a library's tables may claim: rows of a parameter table, and the characters of
/// any string of a descriptor or a table before its terminator.
inline constexpr std::size_t kMaxParams = 256;
inline constexpr std::size_t kMaxManifestText = 4096;
inline constexpr std::uint32_t kMaxManifestPlugins = 256;

/// Checks a parameter table: every name present, unique and short, a known type, finite bounds
/// with min <= max (integers within +-2^53), enum choices present, and a default that is JSON and
/// valid for its own row. \throws ConfigError "parameter table: ...".
INKLEARN_CORE_EXPORT void check_param_table(const ParamTable& table);

/// The checks in order: ABI version, a count of 1..256, each descriptor present with its ABI
/// version, every string present and terminated within 4096 characters, the build id, the kind,
/// ids unique (against `loaded` and within the manifest) and each parameter table. Only memory
/// the manifest points at is read; a count smaller than the claim cannot be told from a true one.
/// \returns the descriptors. \throws PluginLoadError naming `path` and the problem.
INKLEARN_CORE_EXPORT std::vector<const PluginDescriptor*> check_manifest(const PluginManifest* manifest,
                                                                         const std::string& path,
                                                                         const std::vector<PluginInfo>& loaded);

}  // namespace inklearn
