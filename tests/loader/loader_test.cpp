#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <string>

#include "inklearn/core/errors.hpp"
#include "inklearn/core/loader.hpp"
#include "manifest_check.hpp"

using Catch::Matchers::Contains;
using inklearn::PluginRegistry;

namespace {
const std::filesystem::path kFixtures = INKLEARN_FIXTURE_DIR;

Eigen::MatrixXd samples() {
  Eigen::MatrixXd X(4, 2);
  X << 0, 0, 2, 0, 0, 2, 2, 2;
  return X;
}
}  // namespace

TEST_CASE("a good plugin loads, describes itself and fits") {
  PluginRegistry reg;
  reg.add_directory(kFixtures / "good");
  REQUIRE(reg.rejected().empty());
  REQUIRE(reg.plugins().size() == 1);
  const auto& info = reg.get("single-gaussian");
  CHECK(info.descriptor->kind == inklearn::PluginKind::kMixtureModel);
  CHECK(std::string(info.descriptor->version) == "0.1.0");
  auto model = reg.create_as<inklearn::MixtureModel>("single-gaussian", {{"reg_covar", 0.0}});
  CHECK(model->label() == "single-gaussian@0.1.0");
  const auto fit = model->fit(samples(), {});
  CHECK(fit.mixture[0].mean.isApprox(Eigen::Vector2d(1, 1)));
  CHECK(fit.axes.l2.size() == 4);  // filled by core for every plugin
}

TEST_CASE("instances keep their library loaded after the registry is gone") {
  std::shared_ptr<inklearn::MixtureModel> model;
  {
    PluginRegistry reg;
    reg.add_directory(kFixtures / "good");
    model = reg.create_as<inklearn::MixtureModel>("single-gaussian", nullptr);
  }
  CHECK(model->fit(samples(), {}).mixture.size() == 1);
}

TEST_CASE("exceptions of private types thrown inside a plugin arrive as core errors with the message") {
  std::shared_ptr<inklearn::MixtureModel> model;
  {
    PluginRegistry reg;
    reg.add_directory(kFixtures / "good");
    model = reg.create_as<inklearn::MixtureModel>("single-gaussian", {{"throw_private", true}});
  }
  CHECK_THROWS_AS(model->fit(samples(), {}), inklearn::AlgorithmError);
  CHECK_THROWS_WITH(model->fit(samples(), {}),
                    Contains("single-gaussian@0.1.0") && Contains("private exception type from fit"));
}

TEST_CASE("a factory that throws gives a PluginLoadError naming the file and the reason") {
  PluginRegistry reg;
  reg.add_directory(kFixtures / "good");
  CHECK_THROWS_AS(reg.create("single-gaussian", inklearn::PluginKind::kMixtureModel, {{"fail_in_factory", true}}),
                  inklearn::PluginLoadError);
  CHECK_THROWS_WITH(reg.create("single-gaussian", inklearn::PluginKind::kMixtureModel, {{"fail_in_factory", true}}),
                    Contains("inklearn_plugin_fixture_good.so") && Contains("factory refused to build"));
}

TEST_CASE("bad parameters are config errors with the JSON pointer; unknown keys are never dropped") {
  PluginRegistry reg;
  reg.add_directory(kFixtures / "good");
  CHECK_THROWS_WITH(
      reg.create("single-gaussian", inklearn::PluginKind::kMixtureModel, {{"reg_covr", 1.0}}, "/mixture/params"),
      Contains("/mixture/params/reg_covr") && Contains("unknown parameter"));
  CHECK_THROWS_WITH(
      reg.create("single-gaussian", inklearn::PluginKind::kMixtureModel, {{"reg_covar", -1.0}}, "/mixture/params"),
      Contains("/mixture/params/reg_covar"));
}

TEST_CASE("a plugin of the wrong kind for a slot is refused") {
  PluginRegistry reg;
  reg.add_directory(kFixtures / "good");
  CHECK_THROWS_WITH(reg.create("single-gaussian", inklearn::PluginKind::kRegressor, nullptr, "/regressor"),
                    Contains("/regressor") && Contains("is a mixture-model") && Contains("needs a regressor"));
}

TEST_CASE("an unknown id lists the loaded plugins") {
  PluginRegistry reg;
  reg.add_directory(kFixtures / "good");
  CHECK_THROWS_WITH(reg.get("gmx"), Contains("unknown plugin 'gmx'") && Contains("single-gaussian"));
}

TEST_CASE("a missing file names the path and what to check") {
  PluginRegistry reg;
  CHECK_THROWS_AS(reg.load_file(kFixtures / "nowhere" / "inklearn_plugin_x.so"), inklearn::PluginLoadError);
  CHECK_THROWS_WITH(reg.load_file(kFixtures / "nowhere" / "inklearn_plugin_x.so"),
                    Contains("inklearn_plugin_x.so") && Contains("no such plugin file"));
  reg.add_directory(kFixtures / "nowhere");
  REQUIRE(reg.rejected().size() == 1);
  CHECK_THAT(reg.rejected()[0].reason, Contains("does not exist"));
}

TEST_CASE("a shared library that is not a plugin is refused") {
  PluginRegistry reg;
  reg.add_directory(kFixtures / "notplugin");
  REQUIRE(reg.rejected().size() == 1);
  CHECK_THAT(reg.rejected()[0].reason, Contains("not an inklearn plugin") && Contains("INKLEARN_PLUGIN"));
}

TEST_CASE("a file that is not a library is refused with the loader's reason") {
  PluginRegistry reg;
  reg.add_directory(kFixtures / "garbage");
  REQUIRE(reg.rejected().size() == 1);
  CHECK_THAT(reg.rejected()[0].reason, Contains("inklearn_plugin_garbage.so") && Contains("cannot load"));
}

TEST_CASE("a library that crashes in its static constructor is refused; the host lives on") {
  PluginRegistry reg;
  reg.add_directory(kFixtures / "crash-on-load");
  reg.add_directory(kFixtures / "good");
  REQUIRE(reg.rejected().size() == 1);
  CHECK_THAT(reg.rejected()[0].reason,
             Contains("inklearn_plugin_fixture_crash.so") && Contains("crashed while loading (signal 11, SIGSEGV"));
  CHECK(reg.contains("single-gaussian"));
  CHECK_FALSE(reg.contains("crash-on-load"));
}

TEST_CASE("one probe of a folder names the library that crashes and the one that exits, and goes on") {
  PluginRegistry reg;
  reg.add_directory(kFixtures / "mixed");  // a_first, m_crash, m_exit, z_last
  REQUIRE(reg.rejected().size() == 2);
  CHECK_THAT(reg.rejected()[0].reason,
             Contains("inklearn_plugin_m_crash.so") && Contains("crashed while loading (signal 11, SIGSEGV"));
  CHECK_THAT(reg.rejected()[1].reason,
             Contains("inklearn_plugin_m_exit.so") && Contains("ended the process while loading (exit status 0"));
  CHECK(reg.contains("first"));
  CHECK(reg.contains("last"));
  // One file on its own gets the same probe.
  PluginRegistry one;
  CHECK_THROWS_WITH(one.load_file(kFixtures / "mixed" / "inklearn_plugin_m_exit.so"), Contains("ended the process"));
}

TEST_CASE("manifests that lie are refused by check_manifest with the reason") {
  using inklearn::ParamSpec;
  using inklearn::ParamType;
  static const ParamSpec good_row[] = {{"k", ParamType::kInteger, "3", 1, 10, nullptr, false, "k"}};
  inklearn::PluginDescriptor d{inklearn::kAbiVersion,
                               inklearn::PluginKind::kMixtureModel,
                               "x",
                               "1",
                               "s",
                               inklearn::core_build_id(),
                               good_row,
                               1,
                               [](const inklearn::Params&) -> inklearn::Plugin* { return nullptr; }};
  const inklearn::PluginDescriptor* list[] = {&d};
  inklearn::PluginManifest m{inklearn::kAbiVersion, 1, list};
  CHECK(inklearn::check_manifest(&m, "f.so", {}).size() == 1);
  m.count = 100000;  // more than any library holds: refused before reading the entries
  CHECK_THROWS_WITH(inklearn::check_manifest(&m, "f.so", {}), Contains("claims 100000 plugins"));
  m.count = 1;
  d.n_params = 1u << 20;
  CHECK_THROWS_WITH(inklearn::check_manifest(&m, "f.so", {}), Contains("1048576 rows"));
  static const ParamSpec bad_default[] = {{"k", ParamType::kInteger, "30", 1, 10, nullptr, false, "k"}};
  d.params = bad_default;
  d.n_params = 1;
  CHECK_THROWS_WITH(inklearn::check_manifest(&m, "f.so", {}),
                    Contains("'k' (row 1)") && Contains("breaks its own row"));
  static const ParamSpec nan_bounds[] = {{"k", ParamType::kNumber, "3", NAN, 10, nullptr, false, "k"}};
  d.params = nan_bounds;
  CHECK_THROWS_WITH(inklearn::check_manifest(&m, "f.so", {}), Contains("must be finite"));
  static const ParamSpec no_choices[] = {{"k", ParamType::kEnum, "\"a\"", 0, 0, nullptr, false, "k"}};
  d.params = no_choices;
  CHECK_THROWS_WITH(inklearn::check_manifest(&m, "f.so", {}), Contains("choices of 'k' (row 1) is missing"));
  static const ParamSpec unnamed[] = {{nullptr, ParamType::kBoolean, "true", 0, 0, nullptr, false, "k"}};
  d.params = unnamed;
  CHECK_THROWS_WITH(inklearn::check_manifest(&m, "f.so", {}), Contains("name of row 1 is missing"));
  const std::string long_id(5000, 'x');
  d.params = good_row;
  d.id = long_id.c_str();
  CHECK_THROWS_WITH(inklearn::check_manifest(&m, "f.so", {}), Contains("longer than 4096"));
}

TEST_CASE("an ABI mismatch is refused before any plugin code runs") {
  PluginRegistry reg;
  reg.add_directory(kFixtures / "abi");
  REQUIRE(reg.rejected().size() == 1);
  CHECK_THAT(reg.rejected()[0].reason, Contains("ABI version 999") &&
                                           Contains("expects " + std::to_string(inklearn::kAbiVersion)) &&
                                           Contains("rebuild"));
  CHECK(reg.plugins().empty());
}

TEST_CASE("a plugin built with another toolchain is refused") {
  PluginRegistry reg;
  reg.add_directory(kFixtures / "build");
  REQUIRE(reg.rejected().size() == 1);
  CHECK_THAT(reg.rejected()[0].reason, Contains("another toolchain") && Contains("same toolchain"));
}

TEST_CASE("duplicate ids are refused, naming both files") {
  PluginRegistry reg;
  reg.add_directory(kFixtures / "dup");
  REQUIRE(reg.plugins().size() == 1);
  REQUIRE(reg.rejected().size() == 1);
  CHECK_THAT(reg.rejected()[0].reason, Contains("duplicate plugin id 'single-gaussian'") &&
                                           Contains("inklearn_plugin_fixture_good_copy.so") &&
                                           Contains("inklearn_plugin_fixture_zdup.so"));
}

TEST_CASE("the same folder twice does not load a plugin twice") {
  PluginRegistry reg;
  reg.add_directory(kFixtures / "good");
  reg.add_directory(kFixtures / "good");
  CHECK(reg.plugins().size() == 1);
  CHECK(reg.rejected().empty());
}
