#include "inklearn/host/results_dir.hpp"

#include <cstdlib>
#include <fstream>
#include <system_error>
#include <vector>

#include "inklearn/core/errors.hpp"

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

}  // namespace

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
}

ResultsDir::~ResultsDir() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);  // best effort: a destructor must not throw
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
  if (!old.empty()) fs::remove_all(old, ec);
}

}  // namespace inklearn::host
