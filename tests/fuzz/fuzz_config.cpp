// Fuzz target: a run config and a study, the JSON a user writes, read as `inklearn run` and
// `inklearn bench` read them: parsing (duplicate keys refused), schema validation and defaults;
// for a document that passes the study schema, each variant's merge patch on the base config
// and the merged config's own validation.
#include <cstddef>
#include <cstdint>

#include "fuzz_support.hpp"
#include "inklearn/core/json_schema.hpp"
#include "inklearn/host/config.hpp"
#include "inklearn/host/schemas.hpp"
#include "inklearn/host/study.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace inklearn;
  const fuzz::TempInput input(data, size, "-config.json");
  fuzz::expect_clean([&] { (void)host::load_config(input.path()); });
  fuzz::expect_clean([&] {
    const nlohmann::json study = read_json_file(input.path().string());
    const nlohmann::json& schema = host::schema("study");
    require_valid(schema, study, "study");
    const nlohmann::json resolved = host::with_schema_defaults(schema, study);
    if (!resolved.at("base").is_object()) return;  // a file name: read by the study planner
    for (const auto& variant : resolved.at("variants")) {
      const nlohmann::json config =
          host::study::merge_patch(resolved.at("base"), variant.value("patch", nlohmann::json::object()));
      require_valid(host::schema("config"), config, "variant");
      (void)host::with_schema_defaults(host::schema("config"), config);
    }
  });
  return 0;
}
