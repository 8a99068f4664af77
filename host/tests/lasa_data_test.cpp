#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>

#include "inklearn/core/errors.hpp"
#include "inklearn/host/lasa_data.hpp"
#include "io/mat5_layout.hpp"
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

TEST_CASE("lasa: declared sizes that the file does not hold are refused before matio reads them") {
  // Each of these made matio allocate what the file declares (gigabytes for a file of a few
  // hundred bytes) or recurse once per level; the layout check refuses them, naming the variable.
  using inklearn::test::DamagedMat;
  const fs::path dir = inklearn::test::scratch("lasa_damaged");
  fs::create_directories(dir);
  const auto damaged = [&](DamagedMat kind, const char* name) {
    const fs::path file = dir / name;
    inklearn::test::write_damaged_lasa_mat(file, kind);
    return file;
  };
  CHECK_THROWS_WITH(read_lasa_shape(fixtures() / "HugeCell.mat"),
                    Contains("HugeCell.mat: variable 'demos' declares 1 x 350000000 cells") && Contains("64 MiB"));
  CHECK_THROWS_WITH(read_lasa_shape(damaged(DamagedMat::kHugePos, "HugePos.mat")),
                    Contains("HugePos.mat: variable 'demos{1}.pos' declares 2 x 175000000 elements of class double") &&
                        Contains("64 MiB"));
  CHECK_THROWS_WITH(read_lasa_shape(damaged(DamagedMat::kShortPos, "ShortPos.mat")),
                    Contains("ShortPos.mat: variable 'demos{2}.pos' declares 2 x 5 elements of class double (80 bytes "
                             "as stored) but its data holds 64 bytes"));
  CHECK_THROWS_WITH(
      read_lasa_shape(damaged(DamagedMat::kDeepCells, "Deep.mat")),
      Contains("Deep.mat: variable 'demos{1}{1}{1}{1}{1}{1}{1}{1}' is at level 9") && Contains("8 levels are read"));
  CHECK_THROWS_WITH(read_lasa_shape(damaged(DamagedMat::kTruncated, "Cut.mat")),
                    Contains("Cut.mat: variable 1 (at byte 128) declares") && Contains("but the file has 192"));
  CHECK_THROWS_WITH(read_lasa_shape(damaged(DamagedMat::kV73Header, "V73.mat")),
                    Contains("V73.mat: is a MATLAB v7.3 (HDF5) MAT-file"));
}

TEST_CASE("lasa: the layout check's limits name what they count") {
  const fs::path file = fixtures() / "Synthetic.mat";
  check_mat5_layout(file);  // 7 demos of 200 samples: well within the defaults
  Mat5Limits few;
  few.max_arrays = 10;
  CHECK_THROWS_WITH(check_mat5_layout(file, few), Contains("one array too many") && Contains("10 arrays"));
  Mat5Limits small;
  small.max_variable_bytes = 4096;
  CHECK_THROWS_WITH(check_mat5_layout(file, small),
                    Contains("variable 'demos{") && Contains("more than the 4096 bytes"));
  small.max_file_bytes = 1000;
  CHECK_THROWS_WITH(check_mat5_layout(file, small), Contains("Synthetic.mat: is ") && Contains("more than the 1000"));
}

TEST_CASE("lasa: shapes are the .mat stems of the folder") {
  const auto names = list_lasa_shapes(fixtures());
  CHECK(names ==
        std::vector<std::string>{"HugeCell", "NanDemo", "NoDemos", "NotMat", "OneDemo", "Synthetic", "Synthetic2"});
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
