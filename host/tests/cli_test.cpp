#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "cli_runner.hpp"
#include "inklearn/host/commands.hpp"
#include "scratch.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {
using inklearn::test::cli;
using Result = inklearn::test::CliResult;
}  // namespace

TEST_CASE("cli: usage errors exit 2, help and version exit 0") {
  CHECK(cli({"--help"}).code == 0);
  CHECK_THAT(cli({"--version"}).out, Contains("inklearn 0."));
  CHECK(cli({}).code == 2);
  CHECK(cli({"frobnicate"}).code == 2);
  CHECK(cli({"run", "x.json"}).code == 2);  // --out is required
}

TEST_CASE("cli: failures exit 1 with one error paragraph on stderr") {
  const Result missing = cli({"validate", "/nonexistent/config.json"});
  CHECK(missing.code == 1);
  CHECK_THAT(missing.err, Contains("inklearn: error: /nonexistent/config.json: cannot open"));
  CHECK(missing.out.empty());
  const fs::path bad = inklearn::test::scratch("bad.json");
  std::ofstream(bad) << R"({"schema_version": 1, "pipeline": "lasa", "seed": -1})";
  const Result invalid = cli({"validate", bad.string()});
  CHECK(invalid.code == 1);
  CHECK_THAT(invalid.err, Contains("/seed"));
  const Result schema = cli({"schema", "no-such-thing"});
  CHECK(schema.code == 1);
  CHECK_THAT(schema.err, Contains("neither a document schema"));
  const Result param = cli({"fit", "--plugin", "gmm", "--data", bad.string(), "--param", "novalue", "--out",
                            inklearn::test::scratch("never").string()});
  CHECK(param.code == 1);
  CHECK_THAT(param.err, Contains("expected key=value"));
}

TEST_CASE("cli: schema config prints the embedded config schema") {
  const Result r = cli({"schema", "config"});
  REQUIRE(r.code == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["title"] == "inklearn run configuration");
}

TEST_CASE("cli: plugins --json lists plugins, rejected files and the search path") {
  const Result r = cli({"plugins", "--json", "--plugin-path", "/nonexistent/plugins"});
  REQUIRE(r.code == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["search_path"][0] == "/nonexistent/plugins");
  bool missing_reported = false;
  for (const auto& rej : j["rejected"]) missing_reported = missing_reported || rej["file"] == "/nonexistent/plugins";
  CHECK(missing_reported);
  for (const auto& p : j["plugins"]) {
    CHECK(p.contains("id"));
    CHECK(p.contains("kind"));
    CHECK(p.contains("version"));
    CHECK(p.contains("file"));
  }
}
