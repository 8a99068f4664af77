#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>

#include "inklearn/core/errors.hpp"
#include "inklearn/host/lasa_data.hpp"
#include "lasa_fixtures.hpp"
#include "scratch.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using namespace inklearn::host;

namespace {
const fs::path& fixtures() {
  static const fs::path dir = [] {
    const fs::path d = inklearn::test::scratch("lasa_fixtures");
    inklearn::test::write_fixture_set(d);
    return d;
  }();
  return dir;
}
}  // namespace

TEST_CASE("lasa: a well-formed file reads back exactly") {
  const auto demos = inklearn::test::synthetic_demos(7, 200);
  const LasaShape s = read_lasa_shape(fixtures() / "Synthetic.mat");
  CHECK(s.name == "Synthetic");
  CHECK(s.dt == 0.01);
  REQUIRE(s.demos.size() == 7);
  CHECK(s.demos[4].time == demos[4].time);
  CHECK(s.demos[4].position == demos[4].position);
}

TEST_CASE("lasa: bad files are DataErrors that say what is wrong") {
  CHECK_THROWS_WITH(read_lasa_shape(fixtures() / "NoDemos.mat"),
                    Contains("NoDemos.mat") && Contains("no variable 'demos'") && Contains("dt"));
  CHECK_THROWS_WITH(read_lasa_shape(fixtures() / "NanDemo.mat"),
                    Contains("demos{4}") && Contains("sample 18") && Contains("NaN"));
  CHECK_THROWS_WITH(read_lasa_shape(fixtures() / "OneDemo.mat"), Contains("1 demonstration") && Contains("at least 2"));
  CHECK_THROWS_WITH(read_lasa_shape(fixtures() / "NotMat.mat"), Contains("not a readable MATLAB .mat file"));
  CHECK_THROWS_WITH(read_lasa_shape(fixtures() / "Missing.mat"), Contains("no such LASA .mat file"));
  const fs::path extra = inklearn::test::scratch("lasa_extra");
  fs::create_directories(extra);
  auto unequal = inklearn::test::synthetic_demos(3, 50);
  unequal[2] = inklearn::test::synthetic_demos(1, 40).front();
  inklearn::test::write_lasa_mat(extra / "Unequal.mat", unequal);
  CHECK_THROWS_WITH(read_lasa_shape(extra / "Unequal.mat"), Contains("demos{3}") && Contains("same count"));
  auto backwards = inklearn::test::synthetic_demos(2, 50);
  backwards[1].time[10] = backwards[1].time[9];
  inklearn::test::write_lasa_mat(extra / "Backwards.mat", backwards);
  CHECK_THROWS_WITH(read_lasa_shape(extra / "Backwards.mat"), Contains("strictly increasing at sample 11"));
}

TEST_CASE("lasa: shapes are the .mat stems of the folder") {
  const auto names = list_lasa_shapes(fixtures());
  CHECK(names == std::vector<std::string>{"NanDemo", "NoDemos", "NotMat", "OneDemo", "Synthetic", "Synthetic2"});
  CHECK_THROWS_WITH(list_lasa_shapes("/nonexistent/lasa"), Contains("does not exist"));
}

TEST_CASE("lasa: the data folder is the config's, then $INKLEARN_LASA_DIR, then shared/ above") {
  const fs::path root = inklearn::test::scratch("lasa_dir_test");
  fs::create_directories(root / "shared" / "data" / "lasa" / "mat");
  fs::create_directories(root / "repo" / "configs");
  fs::create_directories(root / "mine");
  unsetenv("INKLEARN_LASA_DIR");
  CHECK(resolve_lasa_dir(std::nullopt, root / "repo" / "configs") == root / "shared" / "data" / "lasa" / "mat");
  CHECK(resolve_lasa_dir(std::string("../../mine"), root / "repo" / "configs") == root / "mine");
  CHECK_THROWS_WITH(resolve_lasa_dir(std::string("nowhere"), root), Contains("/data/lasa_dir") && Contains("nowhere"));
  setenv("INKLEARN_LASA_DIR", (root / "mine").c_str(), 1);
  CHECK(resolve_lasa_dir(std::nullopt, root / "repo" / "configs") == root / "mine");
  setenv("INKLEARN_LASA_DIR", (root / "gone").c_str(), 1);
  CHECK_THROWS_WITH(resolve_lasa_dir(std::nullopt, root), Contains("$INKLEARN_LASA_DIR"));
  unsetenv("INKLEARN_LASA_DIR");
  fs::remove_all(root / "shared");
  // Without it the search goes on above the scratch folder: it fails, or finds a folder outside.
  try {
    const fs::path found = resolve_lasa_dir(std::nullopt, root / "repo" / "configs");
    CHECK(found.string().rfind(root.string(), 0) == std::string::npos);
  } catch (const inklearn::DataError& e) {
    CHECK_THAT(e.what(), Contains("cannot find the LASA data") && Contains((root / "shared/data/lasa/mat").string()));
  }
}

TEST_CASE("lasa: the original CShape file has 7 demos of 1000 samples ending at the origin") {
  const char* env = std::getenv("INKLEARN_LASA_DIR");
  const fs::path dir = env != nullptr && *env != '\0' ? fs::path(env) : fs::path(INKLEARN_LASA_DEFAULT_DIR);
  if (!fs::exists(dir / "CShape.mat")) {
    WARN("SKIPPED: no LASA data in " << dir << " (set INKLEARN_LASA_DIR)");
    return;
  }
  const LasaShape s = read_lasa_shape(dir / "CShape.mat");
  REQUIRE(s.demos.size() == 7);
  for (const auto& d : s.demos) {
    CHECK(d.time.size() == 1000);
    CHECK(d.time[0] == 0.0);
    CHECK(d.position.row(999).norm() < 1e-9);
  }
  CHECK(s.dt > 0.0);
  CHECK(list_lasa_shapes(dir).size() == 30);
}
