// The only translation unit that includes Boost.DLL.
#include "inklearn/core/loader.hpp"

#include <dlfcn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <sstream>

#include <boost/dll/runtime_symbol_info.hpp>
#include <boost/dll/shared_library.hpp>

#include "inklearn/core/errors.hpp"
#include "manifest_check.hpp"

namespace inklearn {

namespace dll = boost::dll;

struct PluginRegistry::Library {
  dll::shared_library lib;
};

// Lets the registry set the descriptor of a freshly created instance.
struct PluginAccess {
  static void set(Plugin& p, const PluginDescriptor* d) { p.descriptor_ = d; }
};

PluginRegistry::PluginRegistry() = default;
PluginRegistry::~PluginRegistry() = default;

std::vector<std::filesystem::path> PluginRegistry::default_search_path() {
  std::vector<std::filesystem::path> out;
  try {
    const std::filesystem::path exe = dll::program_location().string();
    out.push_back(exe.parent_path().parent_path() / "lib" / "inklearn" / "plugins");
  } catch (const std::exception&) {
    // program_location() cannot fail on Linux with /proc mounted; without it only the env path remains.
  }
  if (const char* env = std::getenv("INKLEARN_PLUGIN_PATH")) {
    std::string s = env, item;
    std::istringstream in(s);
    while (std::getline(in, item, ':'))
      if (!item.empty()) out.emplace_back(item);
  }
  return out;
}

void PluginRegistry::add_directory(const std::filesystem::path& dir) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    rejected_.push_back({dir.string(), "plugin folder does not exist or is not a folder"});
    return;
  }
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("inklearn_plugin_", 0) == 0 && e.path().extension() == ".so") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    try {
      load_file(f);
    } catch (const PluginLoadError& e) {
      rejected_.push_back({f.string(), e.what()});
    }
  }
}

namespace {

// A descriptor string: present and at most kMaxManifestText characters before its terminator.
bool bounded_string(const char* text) {
  return text != nullptr && strnlen(text, kMaxManifestText + 1) <= kMaxManifestText;
}

// An accepted plugin library stays loaded until the process ends (RTLD_NODELETE, set by opening
// it once more with RTLD_NOLOAD): the libraries plugins bring along are not all made to be
// unloaded (gflags, which Ceres pulls in through glog, keeps its flag registry in memory that
// only its own statics point to, so unloading it loses that memory; others keep thread-local
// state or atexit handlers). The registry's handles still close; the mapping stays.
void keep_loaded(const std::string& path) {
  void* pinned = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL | RTLD_NOLOAD | RTLD_NODELETE);
  if (pinned != nullptr) ::dlclose(pinned);
}

// Loads `path` and reads its manifest in a forked child first: a library that crashes (or exits)
// in its static constructors or its manifest function takes down only the child, and the host
// refuses it with the signal instead of dying. Whatever else is wrong is left to the real load,
// which reports it with a better message. fork() is safe here because plugins are loaded before
// any worker thread starts (the child only runs the dynamic loader and the manifest function).
void probe_in_child(const std::string& path) {
  const pid_t pid = ::fork();
  if (pid < 0) return;  // no process to spare: load in-process, unprotected
  if (pid == 0) {
    // Die of the signal itself (not a sanitizer's or debugger's handler), without a core file.
    const rlimit no_core{0, 0};
    ::setrlimit(RLIMIT_CORE, &no_core);
    for (int sig : {SIGSEGV, SIGBUS, SIGILL, SIGFPE, SIGABRT}) std::signal(sig, SIG_DFL);
    void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle != nullptr)
      if (auto* manifest = reinterpret_cast<ManifestFunction*>(::dlsym(handle, kManifestSymbol))) (void)manifest();
    ::_exit(0);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return;
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    const char* name = ::sigabbrev_np(sig);
    throw PluginLoadError(path + ": crashed while loading (signal " + std::to_string(sig) + ", SIG" +
                          (name != nullptr ? name : "?") +
                          ", in its static constructors or manifest function); the host did not load it. "
                          "Fix the plugin or remove it from the plugin path");
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) != 0)
    throw PluginLoadError(path + ": ended the process while loading (exit status " +
                          std::to_string(WEXITSTATUS(status)) +
                          ", from its static constructors or manifest function); the host did not load it");
}

}  // namespace

std::vector<const PluginDescriptor*> check_manifest(const PluginManifest* m, const std::string& path,
                                                    const std::vector<PluginInfo>& loaded) {
  if (m == nullptr) throw PluginLoadError(path + ": the manifest function returned null");
  // abi_version is the first field: read it before anything else.
  if (m->abi_version != kAbiVersion)
    throw PluginLoadError(path + ": ABI version " + std::to_string(m->abi_version) + ", this host expects " +
                          std::to_string(kAbiVersion) + "; rebuild the plugin against this inklearn");
  if (m->count == 0 || m->plugins == nullptr) throw PluginLoadError(path + ": the manifest lists no plugins");
  if (m->count > kMaxManifestPlugins)
    throw PluginLoadError(path + ": the manifest claims " + std::to_string(m->count) + " plugins, at most " +
                          std::to_string(kMaxManifestPlugins) + " are allowed (a corrupt manifest?)");
  std::vector<const PluginDescriptor*> found;
  for (std::uint32_t i = 0; i < m->count; ++i) {
    const PluginDescriptor* d = m->plugins[i];
    if (d == nullptr) throw PluginLoadError(path + ": manifest entry " + std::to_string(i) + " is null");
    if (d->abi_version != kAbiVersion)
      throw PluginLoadError(path + ": plugin " + std::to_string(i) + " has ABI version " +
                            std::to_string(d->abi_version) + ", this host expects " + std::to_string(kAbiVersion));
    if (!bounded_string(d->id) || *d->id == '\0' || !bounded_string(d->version) || !bounded_string(d->summary) ||
        d->create == nullptr || !bounded_string(d->build_id) || (d->n_params > 0 && d->params == nullptr))
      throw PluginLoadError(path +
                            ": incomplete descriptor (id, version, summary, build id, params or factory missing, "
                            "or a string longer than " +
                            std::to_string(kMaxManifestText) + " characters)");
    if (std::string(d->build_id) != core_build_id())
      throw PluginLoadError(path + ": built with '" + d->build_id + "' but this inklearn core with '" +
                            core_build_id() +
                            "'; Eigen types cross the boundary, so rebuild the plugin with the same toolchain");
    if (std::string(kind_name(d->kind)) == "unknown")
      throw PluginLoadError(path + ": plugin '" + d->id + "' declares unknown kind " +
                            std::to_string(static_cast<std::uint32_t>(d->kind)));
    const std::string id = d->id;
    for (const auto& p : loaded)
      if (id == p.descriptor->id)
        throw PluginLoadError(path + ": duplicate plugin id '" + id + "', already loaded from " + p.path +
                              "; remove one of the two files or give one another id");
    for (const PluginDescriptor* other : found)
      if (id == other->id) throw PluginLoadError(path + ": duplicate plugin id '" + id + "' within this library");
    try {
      check_param_table(ParamTable{d->params, d->n_params});
    } catch (const Error& e) {
      throw PluginLoadError(path + ": plugin '" + id + "': " + e.what());
    }
    found.push_back(d);
  }
  return found;
}

void PluginRegistry::load_file(const std::filesystem::path& file) {
  const std::string path = std::filesystem::absolute(file).lexically_normal().string();
  for (const auto& p : plugins_)
    if (p.path == path) return;  // already loaded from an overlapping search path
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw PluginLoadError(path + ": no such plugin file; check the path or INKLEARN_PLUGIN_PATH");
  probe_in_child(path);
  auto library = std::make_shared<Library>();
  try {
    // The throwing overload: its message carries dlerror() (the error_code one does not, 1.74).
    library->lib.load(path, dll::load_mode::rtld_now | dll::load_mode::rtld_local);
  } catch (const std::exception& e) {
    throw PluginLoadError(path + ": cannot load the library: " + e.what() +
                          "; rebuild the plugin against this inklearn, with the same compiler");
  }
  if (!library->lib.has(kManifestSymbol))
    throw PluginLoadError(path + ": not an inklearn plugin (no '" + std::string(kManifestSymbol) +
                          "' symbol); plugins export it with INKLEARN_PLUGIN(descriptor)");
  const PluginManifest* m = nullptr;
  try {
    m = library->lib.get<ManifestFunction>(kManifestSymbol)();
  } catch (const std::exception& e) {
    throw PluginLoadError(path + ": reading the plugin manifest failed: " + e.what());
  }
  std::vector<PluginInfo> found;
  for (const PluginDescriptor* d : check_manifest(m, path, plugins_)) found.push_back({path, d});
  keep_loaded(path);
  for (auto& f : found) {
    plugins_.push_back(f);
    libraries_.push_back(library);  // parallel to plugins_
  }
}

bool PluginRegistry::contains(const std::string& id) const {
  return std::any_of(plugins_.begin(), plugins_.end(), [&](const PluginInfo& p) { return id == p.descriptor->id; });
}

const PluginInfo& PluginRegistry::get(const std::string& id) const {
  for (const auto& p : plugins_)
    if (id == p.descriptor->id) return p;
  std::ostringstream msg;
  msg << "unknown plugin '" << id << "'; loaded plugins:";
  for (const auto& p : plugins_) msg << " " << p.descriptor->id;
  if (plugins_.empty()) msg << " (none)";
  if (!rejected_.empty()) {
    msg << "; rejected files:";
    for (const auto& r : rejected_) msg << "\n  " << r.path << ": " << r.reason;
  }
  msg << "\n(search path: the build's plugin folder, $INKLEARN_PLUGIN_PATH and the config's plugin_paths)";
  throw PluginLoadError(msg.str());
}

std::shared_ptr<Plugin> PluginRegistry::create(const std::string& id, PluginKind kind, const nlohmann::json& params,
                                               const std::string& where) const {
  const PluginInfo& info = get(id);
  const PluginDescriptor* d = info.descriptor;
  if (d->kind != kind)
    throw PluginLoadError((where.empty() ? std::string() : where + ": ") + "plugin '" + id + "' is a " +
                          kind_name(d->kind) + ", but this slot needs a " + kind_name(kind));
  const Params resolved = Params::resolve(ParamTable{d->params, d->n_params}, params, where);
  std::shared_ptr<Library> keep;
  for (std::size_t i = 0; i < plugins_.size(); ++i)
    if (plugins_[i].descriptor == d) keep = libraries_[i];  // libraries_ is parallel to plugins_
  Plugin* raw = nullptr;
  try {
    raw = d->create(resolved);
  } catch (const ConfigError& e) {
    throw ConfigError((where.empty() ? std::string() : where + ": ") + "plugin '" + id + "': " + e.what());
  } catch (const std::exception& e) {
    throw PluginLoadError(info.path + ": plugin '" + id + "' failed to create an instance: " + e.what());
  } catch (...) {
    throw PluginLoadError(info.path + ": plugin '" + id + "' threw a non-standard exception from its factory");
  }
  if (raw == nullptr) throw PluginLoadError(info.path + ": plugin '" + id + "' factory returned null");
  // The deleter owns the library: code stays mapped until the last instance is gone.
  std::shared_ptr<Plugin> instance(raw, [keep](Plugin* p) { delete p; });
  if (instance->kind() != d->kind)
    throw PluginLoadError(info.path + ": plugin '" + id + "' created an instance of kind " +
                          kind_name(instance->kind()) + " but declares " + kind_name(d->kind));
  PluginAccess::set(*instance, d);
  return instance;
}

}  // namespace inklearn
