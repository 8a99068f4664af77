#include <catch2/catch.hpp>

#include "inklearn/core/errors.hpp"
#include "inklearn/core/json_schema.hpp"
#include "inklearn/core/params.hpp"

using inklearn::ParamSpec;
using inklearn::ParamType;

namespace {
const ParamSpec kSpecs[] = {
    {"components", ParamType::kInteger, "3", 1, 100, nullptr, true, "number of components"},
    {"tol", ParamType::kNumber, "1e-6", 0, 1, nullptr, false, "relative tolerance"},
    {"init", ParamType::kEnum, "\"kmeans++\"", 0, 0, "kmeans++|random", false, "initialisation"},
    {"verbose", ParamType::kBoolean, "false", 0, 0, nullptr, false, "log"},
};
const inklearn::ParamTable kTable{kSpecs, 4};
}  // namespace

TEST_CASE("defaults are filled and typed getters read them") {
  const auto p = inklearn::Params::resolve(kTable, nullptr);
  CHECK(p.integer("components") == 3);
  CHECK(p.number("tol") == Approx(1e-6));
  CHECK(p.string("init") == "kmeans++");
  CHECK_FALSE(p.boolean("verbose"));
  CHECK_THROWS_AS(p.number("nope"), inklearn::ConfigError);
}

TEST_CASE("given values override defaults; auto is accepted where declared") {
  const auto p = inklearn::Params::resolve(kTable, {{"components", "auto"}, {"tol", 0.5}});
  CHECK(p.is_auto("components"));
  CHECK(p.number("tol") == 0.5);
}

TEST_CASE("unknown keys, wrong types and out-of-range values name the JSON pointer") {
  using Catch::Matchers::Contains;
  CHECK_THROWS_WITH(inklearn::Params::resolve(kTable, {{"tolx", 1}}, "/mixture/params"),
                    Contains("/mixture/params/tolx") && Contains("unknown parameter"));
  CHECK_THROWS_WITH(inklearn::Params::resolve(kTable, {{"tol", "small"}}, "/mixture/params"),
                    Contains("/mixture/params/tol"));
  CHECK_THROWS_WITH(inklearn::Params::resolve(kTable, {{"components", 0}}, "/m"), Contains("/m/components"));
  CHECK_THROWS_WITH(inklearn::Params::resolve(kTable, {{"init", "best"}}, "/m"), Contains("/m/init"));
  CHECK_THROWS_AS(inklearn::Params::resolve(kTable, nlohmann::json::array()), inklearn::ConfigError);
}

TEST_CASE("the generated schema rejects additional properties and carries defaults and docs") {
  const auto s = inklearn::params_schema(kTable);
  CHECK(s["additionalProperties"] == false);
  CHECK(s["properties"]["tol"]["default"] == 1e-6);
  CHECK(s["properties"]["init"]["enum"].size() == 2);
  CHECK(inklearn::validate_against_schema(s, {{"components", 4}}).empty());
  CHECK_FALSE(inklearn::validate_against_schema(s, {{"bogus", 4}}).empty());
}

TEST_CASE("key=value assignments parse JSON values and fall back to strings") {
  nlohmann::json j = nlohmann::json::object();
  inklearn::parse_param_assignment("components=8", j);
  inklearn::parse_param_assignment("init=kmeans++", j);
  inklearn::parse_param_assignment("tol=1e-3", j);
  CHECK(j["components"] == 8);
  CHECK(j["init"] == "kmeans++");
  CHECK(j["tol"] == 1e-3);
  CHECK_THROWS_AS(inklearn::parse_param_assignment("novalue", j), inklearn::ConfigError);
}

TEST_CASE("schema violations report nested JSON pointers") {
  const nlohmann::json schema = {{"type", "object"},
                                 {"properties", {{"a", {{"type", "array"}, {"items", {{"type", "number"}}}}}}}};
  const auto v = inklearn::validate_against_schema(schema, {{"a", {1, "x"}}});
  REQUIRE_FALSE(v.empty());
  CHECK(v.front().pointer == "/a/1");
}

TEST_CASE("a failed enum lists the allowed values and what was given; a violation is listed once") {
  using Catch::Matchers::Contains;
  const nlohmann::json schema = {{"type", "object"},
                                 {"definitions", {{"mode", {{"enum", {"fast", "exact"}}}}}},
                                 {"properties",
                                  {{"mode", {{"$ref", "#/definitions/mode"}}},
                                   {"steps", {{"oneOf", {{{"const", "auto"}}, {{"type", "integer"}, {"minimum", 3}}}}}},
                                   {"list", {{"type", "array"}, {"items", {{"enum", {1, 2}}}}}}}}};
  const auto mode = inklearn::validate_against_schema(schema, {{"mode", "slow"}});
  REQUIRE(mode.size() == 1);
  CHECK(mode.front().pointer == "/mode");
  CHECK(mode.front().message == "must be one of \"fast\", \"exact\"; got \"slow\"");
  const auto item = inklearn::validate_against_schema(schema, {{"list", {1, 5}}});
  REQUIRE_FALSE(item.empty());
  CHECK(item.front().pointer == "/list/1");
  CHECK_THAT(item.front().message, Contains("must be one of 1, 2; got 5"));
  // A plugin parameter's enum, through Params::resolve.
  CHECK_THROWS_WITH(inklearn::Params::resolve(kTable, {{"init", "best"}}, "/m"),
                    Contains("/m/init: must be one of \"kmeans++\", \"random\"; got \"best\""));
  for (const auto& doc : {nlohmann::json{{"steps", 1}}, nlohmann::json{{"mode", 3}}, nlohmann::json{{"list", {7}}}}) {
    const auto v = inklearn::validate_against_schema(schema, doc);
    REQUIRE_FALSE(v.empty());
    for (std::size_t i = 0; i < v.size(); ++i)
      for (std::size_t j = i + 1; j < v.size(); ++j)
        CHECK_FALSE((v[i].pointer == v[j].pointer && v[i].message == v[j].message));
  }
}

TEST_CASE("a table changed in place is validated by its new content, not by what was cached for its address") {
  ParamSpec specs[] = {
      {"k", ParamType::kInteger, "3", 1, 10, nullptr, false, "count"},
  };
  const inklearn::ParamTable table{specs, 1};
  CHECK(inklearn::Params::resolve(table, nullptr).integer("k") == 3);
  CHECK_THROWS_AS(inklearn::Params::resolve(table, {{"k", 20}}), inklearn::ConfigError);
  // The same memory now holds another table (as when a library is unloaded and another one is
  // loaded at its address): other default, other bounds.
  specs[0] = {"k", ParamType::kInteger, "7", 1, 100, nullptr, false, "count"};
  CHECK(inklearn::Params::resolve(table, nullptr).integer("k") == 7);
  CHECK(inklearn::Params::resolve(table, {{"k", 20}}).integer("k") == 20);
  CHECK_THROWS_WITH(inklearn::Params::resolve(table, {{"k", 200}}, "/p"),
                    Catch::Matchers::Contains("/p/k") && Catch::Matchers::Contains("100"));
}

TEST_CASE("a value validated before is accepted again, and what differs from it is validated anew") {
  using Catch::Matchers::Contains;
  ParamSpec specs[] = {
      {"k", ParamType::kInteger, "3", 1, 10, nullptr, false, "count"},
      {"w", ParamType::kNumber, "0.5", 0, 1, nullptr, false, "weight"},
  };
  const inklearn::ParamTable table{specs, 2};
  for (int round = 0; round < 3; ++round) {
    const auto p = inklearn::Params::resolve(table, {{"k", 5}, {"w", 0.25}});
    CHECK(p.integer("k") == 5);
    CHECK(p.number("w") == 0.25);
    CHECK(inklearn::Params::resolve(table, {{"k", 5}}).number("w") == 0.5);
    // Equal as numbers to the valid 5, but not an integer: still refused, every time.
    CHECK_THROWS_WITH(inklearn::Params::resolve(table, {{"k", 5.5}, {"w", 0.25}}, "/p"), Contains("/p/k"));
    CHECK_THROWS_WITH(inklearn::Params::resolve(table, {{"k", 11}, {"w", 0.25}}, "/p"), Contains("/p/k"));
    CHECK_THROWS_WITH(inklearn::Params::resolve(table, {{"k", 5}, {"w", 2}}, "/q"), Contains("/q/w"));
  }
  // More distinct valid values than a table remembers, then the first ones again.
  for (int round = 0; round < 2; ++round)
    for (int k = 1; k <= 10; ++k)
      for (const double w : {0.0, 0.125, 0.25, 0.5, 1.0}) {
        const auto p = inklearn::Params::resolve(table, {{"k", k}, {"w", w}});
        CHECK(p.integer("k") == k);
        CHECK(p.number("w") == w);
      }
  CHECK_THROWS_AS(inklearn::Params::resolve(table, {{"k", 0}}), inklearn::ConfigError);
}
