#pragma once
// The page's own script and style (host/src/report/assets/*), compiled into the host by
// host/CMakeLists.txt so that `inklearn report` works from any folder and the page needs no file.
#include <cstddef>
#include <string_view>

namespace inklearn::host::report {

namespace detail {
struct EmbeddedAsset {
  const char* name;
  const char* text;
};
extern const EmbeddedAsset kEmbeddedAssets[];
extern const std::size_t kEmbeddedAssetCount;
}  // namespace detail

/// The text of assets/<name>. \throws std::logic_error when the build embedded no such file.
std::string_view asset(std::string_view name);

}  // namespace inklearn::host::report
