#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "inklearn/core/errors.hpp"
#include "inklearn/host/results_dir.hpp"
#include "scratch.hpp"

namespace fs = std::filesystem;
using inklearn::host::ResultsDir;

namespace {
fs::path fresh(const std::string& name) {
  const fs::path base = inklearn::test::scratch("results");
  fs::create_directories(base);
  const fs::path p = base / name;
  fs::remove_all(p);
  return p;
}

int entries_beside(const fs::path& p) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(p.parent_path()))
    n += e.path().filename().string().rfind(p.filename().string(), 0) == 0;
  return n;
}
}  // namespace

TEST_CASE("results: nothing appears under the final name until commit") {
  const fs::path out = fresh("ok");
  {
    ResultsDir r(out, false);
    r.write_json("a/b.json", {{"x", 1}});
    CHECK(fs::exists(r.staging() / "a" / "b.json"));
    CHECK_FALSE(fs::exists(out));
    r.commit();
  }
  CHECK(fs::exists(out / "a" / "b.json"));
  CHECK(entries_beside(out) == 1);  // no temporary folder left
}

TEST_CASE("results: a failure before commit leaves no folder at all") {
  const fs::path out = fresh("failed");
  try {
    ResultsDir r(out, false);
    r.write_json("half.json", {{"x", 1}});
    throw inklearn::DataError("simulated failure");
  } catch (const inklearn::DataError&) {}
  CHECK_FALSE(fs::exists(out));
  CHECK(entries_beside(out) == 0);
}

TEST_CASE("results: an existing folder needs --force, which replaces it whole") {
  const fs::path out = fresh("existing");
  fs::create_directories(out);
  std::ofstream(out / "old.txt") << "old";
  CHECK_THROWS_WITH(ResultsDir(out, false), Catch::Matchers::Contains("--force"));
  {
    ResultsDir r(out, true);
    r.write_json("new.json", {{"x", 2}});
    CHECK(fs::exists(out / "old.txt"));  // untouched until commit
    r.commit();
  }
  CHECK(fs::exists(out / "new.json"));
  CHECK_FALSE(fs::exists(out / "old.txt"));
  CHECK(entries_beside(out) == 1);
}
