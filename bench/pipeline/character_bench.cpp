// Per-stage times of the character pipeline on one config (default configs/default.json, the 水
// demo): the learning (input, extraction, fit, time encoding, regression, deviation analysis,
// DMP, rendering), the metrics, and the whole pipeline without metrics ("learning"). One JSON
// line per stage and clock (thread CPU time and wall time) with min / median / max over --reps
// runs after one warm-up (bench/common/bench_util.hpp). Pin it to one core: bench/pipeline/run.sh.
#include <algorithm>
#include <iostream>
#include <map>

#include <CLI/CLI.hpp>

#include "bench_util.hpp"
#include "run_support.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Per-stage times of the character pipeline (JSON lines)"};
  std::string config = std::string(INKLEARN_SOURCE_DIR) + "/configs/default.json";
  std::vector<std::string> sets;
  int reps = 20;
  app.add_option("config", config, "character config (default: configs/default.json)");
  app.add_option("--set", sets, "patch the config: /json/pointer=value (repeatable)");
  app.add_option("--reps", reps, "timed runs (after one warm-up)")->check(CLI::Range(1, 100000));
  CLI11_PARSE(app, argc, argv);
  try {
    const nlohmann::json doc = inklearn::bench::patched_config(config, sets);
    inklearn::bench::PreparedRun run = inklearn::bench::prepare(doc);
    const inklearn::RunContext ctx{run.options.seed, nullptr};
    std::map<std::string, std::vector<double>> wall, cpu;
    std::string variant =
        run.plugins.mixture.id + "+" + run.plugins.regressor.id + (run.options.deviation ? "+DA" : "");
    for (int i = 0; i <= reps; ++i) {
      auto result = inklearn::host::character::learn_character(run.options, run.plugins, ctx);
      inklearn::host::character::StageClock clock(result.seconds);
      inklearn::host::character::evaluate(result, run.options, run.plugins);
      clock.lap("metrics");
      if (i == 0) continue;  // warm-up
      for (const auto& [stage, s] : result.seconds.wall) wall[stage].push_back(s);
      for (const auto& [stage, s] : result.seconds.cpu) cpu[stage].push_back(s);
    }
    for (const auto& [clock_name, table] : {std::pair{"cpu", &cpu}, std::pair{"wall", &wall}})
      for (const auto& [stage, values] : *table)
        inklearn::bench::emit({{"task", "character-pipeline"},
                               {"config", config},
                               {"variant", variant},
                               {"stage", stage},
                               {"clock", clock_name}},
                              inklearn::bench::summarise(values));
  } catch (const std::exception& e) {
    std::cerr << "character_bench: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
