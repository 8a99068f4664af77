// The only translation unit that includes Boost.DLL.
#include "inklearn/core/loader.hpp"

#include <dlfcn.h>
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstdint>
#include <cstring>
#include <map>
#include <set>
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

// Why a probe child stopped before it had loaded every library: its wait status as a refusal.
std::string refusal(const std::string& path, int status) {
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    const char* name = ::sigabbrev_np(sig);
    return path + ": crashed while loading (signal " + std::to_string(sig) + ", SIG" + (name != nullptr ? name : "?") +
           ", in its static constructors or manifest function); the host did not load it. "
           "Fix the plugin or remove it from the plugin path";
  }
  return path + ": ended the process while loading (exit status " +
         std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) +
         ", from its static constructors or manifest function); the host did not load it";
}

// Loads `paths` and reads their manifests in a forked child first, in order: a library that
// crashes (or exits) in its static constructors or its manifest function takes down only the
// child, and the host refuses it instead of dying. The child writes each library's index to a
// pipe before loading it, and their count once all are loaded; when it stops short, the last
// index it wrote is the culprit, and a new child goes on with the libraries after it. Returns the
// refusal of each refused index. Whatever else is wrong is left to the real load, which reports it
// with a better message. fork() is safe here because plugins are loaded before any worker thread
// starts (the child only runs the dynamic loader and the manifest functions).
std::map<std::size_t, std::string> probe_in_child(const std::vector<std::string>& paths) {
  std::map<std::size_t, std::string> refused;
  for (std::size_t from = 0; from < paths.size();) {
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) return refused;  // no pipe to spare: load in-process, unprotected
    const pid_t pid = ::fork();
    if (pid < 0) {  // no process to spare: likewise
      ::close(fds[0]);
      ::close(fds[1]);
      return refused;
    }
    if (pid == 0) {
      ::close(fds[0]);
      // Die of the signal itself (not a sanitizer's or debugger's handler), without a core file.
      const rlimit no_core{0, 0};
      ::setrlimit(RLIMIT_CORE, &no_core);
      for (int sig : {SIGSEGV, SIGBUS, SIGILL, SIGFPE, SIGABRT}) std::signal(sig, SIG_DFL);
      const auto say = [&](std::uint64_t k) {
        if (::write(fds[1], &k, sizeof k) != static_cast<ssize_t>(sizeof k)) ::_exit(0);
      };
      for (std::size_t k = from; k < paths.size(); ++k) {
        say(k);
        void* handle = ::dlopen(paths[k].c_str(), RTLD_NOW | RTLD_LOCAL);
        if (handle != nullptr)
          if (auto* manifest = reinterpret_cast<ManifestFunction*>(::dlsym(handle, kManifestSymbol))) (void)manifest();
      }
      say(paths.size());
      ::_exit(0);
    }
    ::close(fds[1]);
    std::uint64_t last = from, k = 0;
    bool heard = false;
    for (;;) {
      const ssize_t n = ::read(fds[0], &k, sizeof k);
      if (n == static_cast<ssize_t>(sizeof k)) {
        last = k;
        heard = true;
      } else if (n < 0 && errno == EINTR) {
        continue;
      } else {
        break;
      }
    }
    ::close(fds[0]);
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0)
      if (errno != EINTR) return refused;
    if (heard && last == paths.size()) break;  // every library loaded in the child
    if (!heard) return refused;                // the child said nothing: leave it to the real loads
    refused[last] = refusal(paths[last], status);
    from = last + 1;
  }
  return refused;
}

// The libraries add_directory has just probed in one child, while it loads them: load_file then
// does not probe them again. Per thread, set for the scope of one add_directory.
thread_local const std::set<std::string>* probed_together = nullptr;

struct ProbedTogether {
  explicit ProbedTogether(const std::set<std::string>& paths) : before(probed_together) { probed_together = &paths; }
  ~ProbedTogether() { probed_together = before; }
  ProbedTogether(const ProbedTogether&) = delete;
  ProbedTogether& operator=(const ProbedTogether&) = delete;
  const std::set<std::string>* before;
};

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
  std::vector<std::string> paths;  // absolute, as load_file names them; the ones not loaded yet
  std::vector<std::filesystem::path> named;
  for (const auto& f : files) {
    const std::string path = std::filesystem::absolute(f).lexically_normal().string();
    if (std::none_of(plugins_.begin(), plugins_.end(), [&](const PluginInfo& p) { return p.path == path; }))
      paths.push_back(path), named.push_back(f);
  }
  const std::map<std::size_t, std::string> refused = probe_in_child(paths);
  std::set<std::string> probed;
  for (std::size_t k = 0; k < paths.size(); ++k)
    if (refused.count(k) == 0) probed.insert(paths[k]);
  const ProbedTogether scope(probed);
  for (std::size_t k = 0; k < paths.size(); ++k) {
    if (const auto it = refused.find(k); it != refused.end()) {
      rejected_.push_back({named[k].string(), it->second});
      continue;
    }
    try {
      load_file(paths[k]);
    } catch (const PluginLoadError& e) {
      rejected_.push_back({named[k].string(), e.what()});
    }
  }
}

void PluginRegistry::load_file(const std::filesystem::path& file) {
  const std::string path = std::filesystem::absolute(file).lexically_normal().string();
  for (const auto& p : plugins_)
    if (p.path == path) return;  // already loaded from an overlapping search path
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw PluginLoadError(path + ": no such plugin file; check the path or INKLEARN_PLUGIN_PATH");
  if (probed_together == nullptr || probed_together->count(path) == 0) {
    const std::map<std::size_t, std::string> refused = probe_in_child({path});
    if (!refused.empty()) throw PluginLoadError(refused.begin()->second);
  }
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
