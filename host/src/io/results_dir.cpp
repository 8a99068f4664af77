#include "inklearn/host/results_dir.hpp"

#include <cstdlib>
#include <fstream>
#include <set>
#include <system_error>
#include <vector>

#include "inklearn/core/errors.hpp"
#include "io/interrupt.hpp"

namespace inklearn::host {
namespace {

namespace fs = std::filesystem;

// A fresh, uniquely named folder "<base>.<tag>-XXXXXX" (mkdtemp: atomic and race-free).
fs::path make_unique_dir(const fs::path& base, const std::string& tag) {
  std::string pattern = base.string() + "." + tag + "-XXXXXX";
  std::vector<char> buffer(pattern.begin(), pattern.end());
  buffer.push_back('\0');
  if (mkdtemp(buffer.data()) == nullptr)
    throw DataError(base.string() + ": cannot create a temporary folder beside it (" +
                    std::error_code(errno, std::generic_category()).message() + ")");
  return fs::path(buffer.data());
}

// `path` absolute, normal and with its symbolic links resolved as far as it exists.
fs::path resolved(const fs::path& path) {
  std::error_code ec;
  fs::path p = fs::absolute(path, ec).lexically_normal();
  if (!p.has_filename() && p.has_parent_path()) p = p.parent_path();  // "dir/" -> "dir"
  const fs::path c = fs::weakly_canonical(p, ec);
  return ec ? p : c;
}

// True when `inner` is `outer` or lies under it.
bool within(const fs::path& inner, const fs::path& outer) {
  auto i = inner.begin();
  for (auto o = outer.begin(); o != outer.end(); ++o, ++i)
    if (i == inner.end() || *i != *o) return false;
  return true;
}

}  // namespace

void refuse_output_over_inputs(const fs::path& out, const std::vector<NamedInput>& inputs, const std::string& option) {
  if (out.empty()) return;
  const fs::path o = resolved(out);
  std::set<std::string> seen;  // a study names the same folder for each of its items
  for (const NamedInput& input : inputs) {
    if (input.path.empty() || !seen.insert(input.path.string()).second) continue;
    const fs::path in = resolved(input.path);
    if (!within(in, o)) continue;
    if (in == o)
      throw ConfigError(option + " " + out.string() + ": is " + input.what + " (" + in.string() +
                        "), an input of the command; the results would replace it: choose another " + option);
    throw ConfigError(option + " " + out.string() + ": the folder holds " + input.what + " (" + in.string() +
                      "), an input of the command; the results would replace the folder and the input with it: "
                      "choose an " +
                      option + " that holds no input");
  }
}

std::vector<NamedInput> config_inputs(const LoadedConfig& config) {
  std::vector<NamedInput> inputs{{config.file, "the config file"}};
  const auto at = [&](const std::string& text) { return (config.dir / fs::path(text)).lexically_normal(); };
  // Every string of `data` that names an existing file or folder beside the config.
  const auto walk = [&](const auto& self, const nlohmann::json& value, const std::string& pointer) -> void {
    if (value.is_object()) {
      for (const auto& [key, v] : value.items()) self(self, v, pointer + "/" + key);
    } else if (value.is_array()) {
      for (std::size_t k = 0; k < value.size(); ++k) self(self, value[k], pointer + "/" + std::to_string(k));
    } else if (value.is_string()) {
      const std::string text = value.get<std::string>();
      std::error_code ec;
      if (text.empty() || text[0] == '@' || !fs::exists(at(text), ec)) return;
      inputs.push_back({at(text), "the input " + pointer + " of " + config.file.string()});
    }
  };
  if (config.resolved.contains("data")) walk(walk, config.resolved["data"], "/data");
  if (config.resolved.contains("plugin_paths") && config.resolved["plugin_paths"].is_array())
    for (const auto& p : config.resolved["plugin_paths"])
      if (p.is_string()) inputs.push_back({at(p.get<std::string>()), "a plugin folder of " + config.file.string()});
  return inputs;
}

ResultsDir::ResultsDir(fs::path final_dir, bool force) : force_(force) {
  if (final_dir.empty()) throw ConfigError("--out: the results folder must not be empty");
  final_ = fs::absolute(final_dir).lexically_normal();
  if (!final_.has_filename()) final_ = final_.parent_path();  // "out/" -> "out"
  std::error_code ec;
  if (fs::exists(final_, ec) && !force_)
    throw ConfigError(final_.string() +
                      ": the results folder already exists; choose another --out or pass --force to replace it");
  fs::create_directories(final_.parent_path(), ec);
  if (ec) throw DataError(final_.parent_path().string() + ": cannot create the folder (" + ec.message() + ")");
  staging_ = make_unique_dir(final_, "tmp");
  interrupt_slot_ = interrupt::remember_path(staging_);  // removed if the program is interrupted
}

ResultsDir::~ResultsDir() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);  // best effort: a destructor must not throw
  interrupt::forget_path(interrupt_slot_);
}

fs::path ResultsDir::file(const std::string& relative) const {
  const fs::path p = staging_ / relative;
  std::error_code ec;
  fs::create_directories(p.parent_path(), ec);
  if (ec) throw DataError(p.parent_path().string() + ": cannot create the folder (" + ec.message() + ")");
  return p;
}

void ResultsDir::write_json(const std::string& relative, const nlohmann::json& document) const {
  const fs::path p = file(relative);
  std::ofstream out(p);
  out << document.dump(2) << '\n';
  if (!out.flush()) throw DataError(p.string() + ": cannot write the file (disk full?)");
}

void ResultsDir::commit() {
  std::error_code ec;
  fs::path old;
  int old_slot = -1;
  {
    // An interrupt now waits until the results are in place (or the old ones are back), so that
    // --out is never left missing between the two renames.
    const interrupt::Deferred hold;
    if (fs::exists(final_, ec)) {
      if (!force_)
        throw ConfigError(final_.string() +
                          ": the results folder appeared while running; not replacing it without --force");
      // Move the old results aside first so the final name is never half-replaced.
      old = make_unique_dir(final_, "old");
      fs::remove(old, ec);
      fs::rename(final_, old, ec);
      if (ec) throw DataError(final_.string() + ": cannot move the old results aside (" + ec.message() + ")");
    }
    fs::rename(staging_, final_, ec);
    if (ec) {
      const std::string reason = ec.message();
      if (!old.empty()) fs::rename(old, final_, ec);  // put the old results back
      throw DataError(final_.string() + ": cannot move the results into place (" + reason + ")");
    }
    committed_ = true;
    interrupt::forget_path(interrupt_slot_);
    if (!old.empty()) old_slot = interrupt::remember_path(old);
  }
  if (!old.empty()) fs::remove_all(old, ec);
  interrupt::forget_path(old_slot);
}

}  // namespace inklearn::host
