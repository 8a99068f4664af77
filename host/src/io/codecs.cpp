// The host's image codecs, opened on first use (codecs.hpp).
#include "io/codecs.hpp"

#include <dlfcn.h>

#include <mutex>

#include "inklearn/core/errors.hpp"
#include "io/codecs_abi.hpp"

namespace inklearn::host::codecs {
namespace {

// Opens the library once per process. By name: the dynamic linker looks along the calling
// object's run path, where libinklearn_core.so was found (the build's lib/, an installation's
// lib/, a Python package's _lib/).
const Table& table() {
  static std::once_flag once;
  static const Table* t = nullptr;
  static std::string error;
  std::call_once(once, [] {
    void* lib = ::dlopen(kLibraryName, RTLD_NOW | RTLD_LOCAL);
    if (lib == nullptr) {
      const char* e = ::dlerror();
      error = std::string(kLibraryName) + ": cannot open the image codecs (" + (e ? e : "unknown error") +
              "); it belongs beside libinklearn_core.so: reinstall or rebuild inklearn";
      return;
    }
    using Accessor = const Table* (*)();
    auto accessor = reinterpret_cast<Accessor>(::dlsym(lib, kTableSymbol));
    const Table* found = accessor != nullptr ? accessor() : nullptr;
    if (found == nullptr || found->version != kCodecsVersion) {
      error = std::string(kLibraryName) + ": not the image codecs of this build (" +
              (found == nullptr ? std::string("no ") + kTableSymbol : "version " + std::to_string(found->version)) +
              "); reinstall or rebuild inklearn";
      return;
    }
    t = found;
  });
  if (t == nullptr) throw PluginLoadError(error);
  return *t;
}

}  // namespace

cv::Mat read(const std::filesystem::path& file, int flags) {
  cv::Mat out;
  table().read(file.string(), flags, &out);
  return out;
}

bool write(const std::filesystem::path& file, const cv::Mat& image, const std::vector<int>& params) {
  return table().write(file.string(), image, params);
}

bool encode(const std::string& ext, const cv::Mat& image, std::vector<unsigned char>& out,
            const std::vector<int>& params) {
  return table().encode(ext, image, &out, params);
}

}  // namespace inklearn::host::codecs
