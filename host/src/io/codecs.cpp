// The host's image codecs, opened on first use (codecs.hpp).
#include "io/codecs.hpp"

#include <dlfcn.h>
#include <sys/resource.h>

#include <mutex>

#include "inklearn/core/errors.hpp"
#include "inklearn/core/plugin.hpp"
#include "io/codecs_abi.hpp"

namespace inklearn::host::codecs {
namespace {

// The library is installed beside libinklearn_core.so (the build's lib/, an installation's lib/,
// a Python package's _lib/): its path from the object that holds one of core's functions. Not the
// dynamic linker's search by name alone: that follows the run path of dlopen's caller, which is
// the sanitizer runtime when dlopen is intercepted (ASan), not this program.
std::string beside_core() {
  Dl_info info{};
  if (::dladdr(reinterpret_cast<void*>(&core_build_id), &info) == 0 || info.dli_fname == nullptr) return "";
  return (std::filesystem::path(info.dli_fname).parent_path() / kLibraryName).string();
}

// Why dlopen failed, in the user's terms: a process whose address space is limited (a study's
// per-run memory limit, ulimit -v) cannot map the library, and reinstalling would not help.
std::string open_failure_advice(const std::string& dl_error) {
  rlimit as{};
  const bool limited = ::getrlimit(RLIMIT_AS, &as) == 0 && as.rlim_cur != RLIM_INFINITY;
  const bool mapping = dl_error.find("map") != std::string::npos || dl_error.find("memory") != std::string::npos;
  if (limited && mapping)
    return ": the process's address space is limited to " + std::to_string(as.rlim_cur >> 20) +
           " MiB (RLIMIT_AS: a study's limits.run_memory_mb / --run-memory, or ulimit -v), too little to map "
           "the library; raise the limit";
  return ": reinstall or rebuild inklearn";
}

// Opens the library once per process: beside core, else by name along the search path.
const Table& table() {
  static std::once_flag once;
  static const Table* t = nullptr;
  static std::string error;
  std::call_once(once, [] {
    const std::string path = beside_core();
    void* lib = path.empty() ? nullptr : ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (lib == nullptr) lib = ::dlopen(kLibraryName, RTLD_NOW | RTLD_LOCAL);
    if (lib == nullptr) {
      const char* e = ::dlerror();
      const std::string why = e != nullptr ? e : "unknown error";
      error = std::string(kLibraryName) + ": cannot open the image codecs (" + why +
              "); it belongs beside libinklearn_core.so" + (path.empty() ? "" : " (" + path + ")") +
              open_failure_advice(why);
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
