// The executor's cost: 水 is learnt once with configs/water-robot.json, then the mujoco-arm plugin
// writes it --reps times (after one warm-up). One JSON line per measurement: CPU seconds of one
// execution (placement check, press test, IK plan, physics and control), simulated seconds, CPU
// seconds per simulated second and simulation steps per CPU second; the learnt and the half-size
// writing. Goal (docs/robot.md): executing 水 under 0.5 s of CPU on one core. Pin it: run.sh.
#include <algorithm>
#include <iostream>

#include <CLI/CLI.hpp>

#include "bench_util.hpp"
#include "inklearn/core/errors.hpp"
#include "run_support.hpp"

namespace {

double median(std::vector<double> v) { return inklearn::bench::summarise(std::move(v)).median_s; }

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"CPU cost of the simulated arm writing a character (JSON lines)"};
  std::string config = std::string(INKLEARN_SOURCE_DIR) + "/configs/water-robot.json";
  std::vector<std::string> sets;
  int reps = 10;
  app.add_option("config", config, "character config with an executor (default: configs/water-robot.json)");
  app.add_option("--set", sets, "patch the config: /json/pointer=value (repeatable)");
  app.add_option("--reps", reps, "timed executions (after one warm-up)")->check(CLI::Range(1, 10000));
  CLI11_PARSE(app, argc, argv);
  try {
    inklearn::bench::PreparedRun run = inklearn::bench::prepare(inklearn::bench::patched_config(config, sets));
    if (!run.plugins.executor) throw inklearn::ConfigError(config + ": the config has no executor slot");
    const inklearn::RunContext ctx{run.options.seed, nullptr};
    auto learnt = inklearn::host::character::learn_character(run.options, run.plugins, ctx);
    std::vector<double> cpu, cpu_half, per_sim, steps_per_s;
    double simulated = 0.0, simulated_half = 0.0;
    long steps = 0;
    for (int i = 0; i <= reps; ++i) {
      auto r = learnt;
      inklearn::host::character::execute_character(r, run.options, run.plugins, ctx);
      if (i == 0) continue;  // warm-up
      const auto& e = r.executed->run;
      simulated = static_cast<double>(e.steps()) * e.dt;
      steps = static_cast<long>(e.steps());
      cpu.push_back(e.cpu_seconds);
      per_sim.push_back(e.cpu_seconds / simulated);
      steps_per_s.push_back(static_cast<double>(e.steps()) / e.cpu_seconds);
      if (r.executed_generalised) {
        cpu_half.push_back(r.executed_generalised->run.cpu_seconds);
        simulated_half = static_cast<double>(r.executed_generalised->run.steps()) * r.executed_generalised->run.dt;
      }
    }
    const nlohmann::json base = {{"config", config},
                                 {"executor", run.plugins.executor->id},
                                 {"strokes", learnt.strokes.size()},
                                 {"clock", "cpu"}};
    nlohmann::json line = base;
    line.update({{"task", "execute"},
                 {"writing", "learnt"},
                 {"simulated_s", simulated},
                 {"steps", steps},
                 {"goal_s", 0.5},
                 {"cpu_per_simulated_s", median(per_sim)},
                 {"steps_per_cpu_s", median(steps_per_s)}});
    inklearn::bench::emit(line, inklearn::bench::summarise(cpu));
    if (!cpu_half.empty()) {
      nlohmann::json half = base;
      half.update({{"task", "execute"}, {"writing", "generalised"}, {"simulated_s", simulated_half}});
      inklearn::bench::emit(half, inklearn::bench::summarise(cpu_half));
    }
  } catch (const std::exception& e) {
    std::cerr << "robot_bench: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
