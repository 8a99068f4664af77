// Regression tests of the robustness sweep of the command line: inputs protected from --out and
// --force, numeric options checked, options that need another one, repeated parameters, missing
// plugin folders, study folders told from files. (Signals: host/tests/cli_signals_e2e.py.)
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "cli_runner.hpp"
#include "inklearn/core/errors.hpp"
#include "inklearn/host/commands.hpp"
#include "inklearn/host/config.hpp"
#include "inklearn/host/results_dir.hpp"
#include "scratch.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;

// A namespace of its own: the unity build joins this file with cli_test.cpp, whose helpers have
// the same names.
namespace robust_test {
using inklearn::test::cli;
using Result = inklearn::test::CliResult;

fs::path fresh(const std::string& name) {
  const fs::path p = inklearn::test::scratch("robust") / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

void write(const fs::path& file, const std::string& text) { std::ofstream(file) << text; }

std::string points_csv() {
  std::string text = "x,y\n";
  for (int i = 0; i < 40; ++i) text += std::to_string(i % 7) + "," + std::to_string((i * 3) % 11) + "\n";
  return text;
}

std::string water_config() {
  return std::string(R"({"schema_version": 1, "pipeline": "character", "data": {"hanzi_dir": ")") +
         INKLEARN_SOURCE_DIR + R"(/tests/data/hanzi", "character": "水"}})";
}

TEST_CASE("robust: fit --out naming the --data file is refused, also with --force") {
  const fs::path dir = fresh("fit_victim");
  const fs::path data = dir / "points.csv";
  write(data, points_csv());
  for (const bool force : {false, true}) {
    std::vector<std::string> args{"fit", "-q", "--plugin", "gmm", "--data", data.string(), "--out", data.string()};
    if (force) args.push_back("--force");
    const Result r = cli(args);
    CHECK(r.code == 1);
    CHECK_THAT(r.err, Contains("--out") && Contains("the --data file") && Contains("choose another --out"));
    CHECK(fs::is_regular_file(data));
  }
  // A folder that holds the data file.
  const Result r = cli({"fit", "-q", "--plugin", "gmm", "--data", data.string(), "--out", dir.string(), "--force"});
  CHECK(r.code == 1);
  CHECK_THAT(r.err, Contains("the folder holds the --data file"));
  CHECK(fs::is_regular_file(data));
}

TEST_CASE("robust: run --out naming or holding the config is refused, also with --force") {
  const fs::path dir = fresh("run_victim");
  const fs::path config = dir / "config.json";
  write(config, water_config());
  const Result folder = cli({"run", "-q", config.string(), "--out", dir.string(), "--force"});
  CHECK(folder.code == 1);
  CHECK_THAT(folder.err, Contains("the folder holds the config file"));
  const Result file = cli({"run", "-q", config.string(), "--out", config.string(), "--force"});
  CHECK(file.code == 1);
  CHECK_THAT(file.err, Contains("is the config file"));
  CHECK(fs::is_regular_file(config));
  CHECK(std::distance(fs::directory_iterator(dir), fs::directory_iterator()) == 1);  // nothing written beside
}

TEST_CASE("robust: the inputs a config names are protected from --out") {
  const fs::path dir = fresh("config_inputs");
  fs::create_directories(dir / "data");
  write(dir / "data" / "img.png", "not read here");
  const fs::path config = dir / "config.json";
  write(
      config,
      R"({"schema_version": 1, "pipeline": "character", "data": {"image": "data/img.png", "hanzi_dir": "@hanzi-writer-data", "character": "水"}})");
  const inklearn::host::LoadedConfig loaded = inklearn::host::load_config(config);
  const auto inputs = inklearn::host::config_inputs(loaded);
  CHECK_THROWS_WITH(inklearn::host::refuse_output_over_inputs(dir / "data", inputs),
                    Contains("/data/image") && Contains("img.png"));
  CHECK_THROWS_WITH(inklearn::host::refuse_output_over_inputs(dir / "data" / "img.png", inputs),
                    Contains("--out") && Contains("is the input /data/image"));
  CHECK_NOTHROW(inklearn::host::refuse_output_over_inputs(dir / "results", inputs));
  CHECK_NOTHROW(inklearn::host::refuse_output_over_inputs(dir / "dat", inputs));  // a name prefix is not a folder
  // Through a symbolic link to the folder as well.
  fs::create_directory_symlink(dir / "data", dir / "link");
  CHECK_THROWS_AS(inklearn::host::refuse_output_over_inputs(dir / "link", inputs), inklearn::ConfigError);
}

TEST_CASE("robust: bench merge --out naming a folder merged is refused, also with --force") {
  const fs::path dir = fresh("merge_victim");
  fs::create_directories(dir / "a");
  write(dir / "a" / "keep.txt", "x");
  for (const fs::path& out : {dir / "a", dir}) {
    const Result r =
        cli({"bench", "merge", (dir / "a").string(), (dir / "a").string(), "--out", out.string(), "--force"});
    CHECK(r.code == 1);
    CHECK_THAT(r.err, Contains("being merged"));
  }
  CHECK(fs::is_regular_file(dir / "a" / "keep.txt"));
  CHECK(cli({"bench", "merge", "--help"}).out.find("--force") != std::string::npos);
}

TEST_CASE("robust: numeric options refuse negative, non-finite and out-of-range values") {
  const std::string out = (inklearn::test::scratch("robust") / "never").string();
  struct Bad {
    std::vector<std::string> args;
    const char* option;
  };
  const std::vector<Bad> cases{
      {{"fit", "--plugin", "gmm", "--data", "x.csv", "--out", out, "--seed", "-1"}, "--seed"},
      {{"fit", "--plugin", "gmm", "--data", "x.csv", "--out", out, "--seed", "1.5"}, "--seed"},
      {{"fit", "--plugin", "gmm", "--data", "x.csv", "--out", out, "--seed", "99999999999999999999999"}, "--seed"},
      {{"bench", "s.json", "--out", out, "--run-timeout", "nan"}, "--run-timeout"},
      {{"bench", "s.json", "--out", out, "--run-timeout", "inf"}, "--run-timeout"},
      {{"bench", "s.json", "--out", out, "--run-timeout", "-3"}, "--run-timeout"},
      {{"bench", "s.json", "--out", out, "--run-memory", "-1"}, "--run-memory"},
      {{"bench", "s.json", "--out", out, "--jobs", "0"}, "--jobs"},
      {{"bench", "s.json", "--out", out, "--jobs", "-2"}, "--jobs"},
      {{"bench", "s.json", "--out", out, "--stop-after", "-1"}, "--stop-after"},
      {{"bench", "s.json", "--out", out, "--slurm", "--runs-per-task", "0"}, "--runs-per-task"},
      {{"bench", "s.json", "--out", out, "--slurm", "--max-array", "-4"}, "--max-array"},
      {{"bench", "s.json", "--out", out, "--slurm", "--cpus-per-task", "0"}, "--cpus-per-task"},
      {{"report", out, "--inline-units", "-1"}, "--inline-units"},
  };
  for (const Bad& b : cases) {
    INFO(b.args.back());
    const Result r = cli(b.args);
    CHECK(r.code == 2);
    CHECK_THAT(r.err, Contains(b.option) && Contains("expected"));
  }
  CHECK_FALSE(fs::exists(out));
}

TEST_CASE("robust: the --slurm options without --slurm are an error naming them") {
  const std::string out = (inklearn::test::scratch("robust") / "never").string();
  for (const std::vector<std::string>& extra : {std::vector<std::string>{"--partition", "foo"},
                                                {"--runs-per-task", "3"},
                                                {"--max-array", "5"},
                                                {"--time", "1:00:00"},
                                                {"--cpus-per-task", "2"},
                                                {"--no-wait"}}) {
    std::vector<std::string> args{"bench", "study.json", "--out", out};
    args.insert(args.end(), extra.begin(), extra.end());
    const Result r = cli(args);
    CHECK(r.code == 1);
    CHECK_THAT(r.err, Contains(extra.front() + ": only with --slurm"));
  }
  CHECK_FALSE(fs::exists(out));
}

TEST_CASE("robust: fit names --plugin for a plugin of another kind, and refuses a repeated --param") {
  const fs::path dir = fresh("fit_options");
  write(dir / "points.csv", points_csv());
  const Result kind =
      cli({"fit", "-q", "--plugin", "dmp", "--data", (dir / "points.csv").string(), "--out", (dir / "f").string()});
  CHECK(kind.code == 1);
  CHECK_THAT(kind.err, Contains("--plugin: plugin 'dmp' is a movement-primitive plugin"));
  const Result twice = cli({"fit", "-q", "--plugin", "gmm", "--data", (dir / "points.csv").string(), "--param",
                            "components=2", "--param", "components=3", "--out", (dir / "f2").string()});
  CHECK(twice.code == 1);
  CHECK_THAT(twice.err, Contains("--param components: the parameter is given twice"));
  CHECK_FALSE(fs::exists(dir / "f"));
  CHECK_FALSE(fs::exists(dir / "f2"));
}

TEST_CASE("robust: a --plugin-path or plugin_paths folder that does not exist is an error naming it") {
  const fs::path dir = fresh("plugin_paths");
  write(dir / "config.json", water_config());
  const Result cli_path = cli(
      {"run", "-q", (dir / "config.json").string(), "--out", (dir / "out").string(), "--plugin-path", "/nonexistent"});
  CHECK(cli_path.code == 1);
  CHECK_THAT(cli_path.err, Contains("--plugin-path /nonexistent: the folder does not exist"));
  write(dir / "paths.json", R"({"schema_version": 1, "pipeline": "character", "plugin_paths": ["missing-plugins"],
                               "data": {"hanzi_dir": "x", "character": "水"}})");
  const Result config_path = cli({"run", "-q", (dir / "paths.json").string(), "--out", (dir / "out").string()});
  CHECK(config_path.code == 1);
  CHECK_THAT(config_path.err, Contains("/plugin_paths/0") && Contains("missing-plugins: the folder does not exist"));
  const Result validate = cli({"validate", (dir / "paths.json").string()});
  CHECK(validate.code == 1);
  CHECK_THAT(validate.err, Contains("missing-plugins: the folder does not exist"));
  CHECK_FALSE(fs::exists(dir / "out"));
}

TEST_CASE("robust: report, bench status and merge tell a file from a study folder") {
  const fs::path dir = fresh("not_a_folder");
  write(dir / "config.json", water_config());
  const Result report = cli({"report", (dir / "config.json").string()});
  CHECK(report.code == 1);
  CHECK_THAT(report.err, Contains("is a file, not a study folder"));
  const Result status = cli({"bench", "status", (dir / "config.json").string()});
  CHECK(status.code == 1);
  CHECK_THAT(status.err, Contains("is a file, not a study folder"));
  const Result missing = cli({"report", (dir / "nope").string()});
  CHECK(missing.code == 1);
  CHECK_THAT(missing.err, Contains("no such folder"));
}

}  // namespace robust_test
