// The character pipeline on characters of a data folder (default: the 60 of configs/table2-60.json
// in the installed hanzi-writer-data package): one JSON line per character (image metrics, ink IoU,
// half-size IoU, DMP errors, CPU time of the learning), then a summary line with the medians. Exits 1 when a DMP
// reproduction misses --max-dmp-error (relative to its stroke's length) or a character fails,
// 77 when the data folder is missing.
//   character_sweep configs/water.json [--data DIR] [--chars 6c34,4e00] [--set /pointer=value]...
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <map>
#include <sstream>

#include <CLI/CLI.hpp>

#include "inklearn/core/errors.hpp"
#include "inklearn/host/trajectory_metrics.hpp"
#include "run_support.hpp"

namespace {
namespace fs = std::filesystem;
constexpr int kSkip = 77;  // no data: CTest reports the test as skipped
using inklearn::bench::PreparedRun;

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// What the sweep gathers over the characters: the columns of the summary's medians, the worst
// DMP error, the strokes (and those over the bound), the characters that failed.
struct Sweep {
  std::map<std::string, std::vector<double>> columns;
  double worst_dmp = 0.0;
  int over_bound = 0, strokes = 0;
  std::vector<std::string> failed;
};

// The characters to run: --chars, or the 60 benchmark characters.
std::vector<std::string> character_list(const std::string& chars) {
  std::vector<std::string> list;
  if (chars.empty()) {
    list = inklearn::bench::benchmark_characters();
  } else {
    std::stringstream ss(chars);
    for (std::string c; std::getline(ss, c, ',');) list.push_back(c);
  }
  return list;
}

// The strokes of `result` whose DMP reproduction misses the bound (relative to the stroke's
// length), with where along the stroke it misses most; counted into the sweep.
nlohmann::json strokes_over_bound(const inklearn::host::character::CharacterResult& result, double max_dmp_error,
                                  Sweep& sweep) {
  nlohmann::json over = nlohmann::json::array();
  for (const auto& s : result.strokes) {
    const double rel = s.dmp_max_error / std::max(s.length, 1e-12);
    sweep.worst_dmp = std::max(sweep.worst_dmp, rel);
    ++sweep.strokes;
    if (rel < max_dmp_error) continue;
    ++sweep.over_bound;
    const Eigen::MatrixXd at = inklearn::host::interpolate(s.reproduction.time, s.reproduction.position, s.learnt.time);
    Eigen::Index worst_step = 0;
    (at - s.learnt.position).rowwise().norm().maxCoeff(&worst_step);
    over.push_back({{"stroke", s.index + 1},
                    {"length", s.length},
                    {"relative_error", rel},
                    {"at", s.learnt.time[worst_step] / s.learnt.time[s.learnt.steps() - 1]}});
  }
  return over;
}

// Learns character `hex` of `dir` with the config `base` and adds its measures to `line` and the sweep.
void run_character(const nlohmann::json& base, const fs::path& dir, const std::string& hex, double max_dmp_error,
                   Sweep& sweep, nlohmann::json& line) {
  PreparedRun run = inklearn::bench::prepare(inklearn::bench::on_character(base, dir, hex));
  const inklearn::RunContext ctx{run.options.seed, nullptr};
  auto result = inklearn::host::character::learn_character(run.options, run.plugins, ctx);
  const double cpu = result.seconds.cpu.at("learning");
  const nlohmann::json m = inklearn::host::character::evaluate(result, run.options, run.plugins);
  nlohmann::json metrics = nlohmann::json::object();
  for (const auto& [id, e] : m["image"].items()) {
    metrics[id] = e["value"];
    if (e["value"].is_number()) sweep.columns[id].push_back(e["value"].get<double>());
  }
  int k = 0;
  for (const auto& s : result.strokes) k += s.fit.mixture.size();
  const nlohmann::json over = strokes_over_bound(result, max_dmp_error, sweep);
  if (!over.empty()) line["dmp_over_bound"] = over;
  sweep.columns["ink_iou"].push_back(result.ink_iou);
  sweep.columns["generalised_ink_iou"].push_back(result.generalised_ink_iou);
  sweep.columns["learning_cpu_s"].push_back(cpu);
  line.update({{"strokes", result.strokes.size()},
               {"skipped", result.skipped.size()},
               {"components", k},
               {"metrics", metrics},
               {"ink_iou", result.ink_iou},
               {"generalised_ink_iou", result.generalised_ink_iou},
               {"dmp_max_relative_error", m["dmp"]["max_relative_error"]},
               {"dmp_max_relative_end_error", m["dmp"]["max_relative_end_error"]},
               {"learning_cpu_s", cpu},
               {"stage_cpu_seconds", result.seconds.cpu}});
}

// The summary line: the medians of the columns and the DMP errors against the bound.
void print_summary(const Sweep& sweep, std::size_t characters, double max_dmp_error) {
  nlohmann::json medians = nlohmann::json::object();
  for (const auto& [id, v] : sweep.columns) medians[id] = median(v);
  std::printf("%s\n", nlohmann::json{{"task", "summary"},
                                     {"characters", characters},
                                     {"failed", sweep.failed},
                                     {"strokes", sweep.strokes},
                                     {"median", medians},
                                     {"dmp_max_relative_error", sweep.worst_dmp},
                                     {"dmp_bound", max_dmp_error},
                                     {"strokes_over_dmp_bound", sweep.over_bound}}
                          .dump()
                          .c_str());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"The character pipeline on every character of a folder (JSON lines)"};
  std::string config, data, chars;
  std::vector<std::string> sets;
  double max_dmp_error = 0.005;
  app.add_option("config", config, "character config (its data is replaced per character)")->required();
  app.add_option("--data", data,
                 "folder of <hex>.json or <char>.json (+ .png); default: the installed hanzi-writer-data package");
  app.add_option("--chars", chars, "comma-separated hex code points (default: the 60 of configs/table2-60.json)");
  app.add_option("--set", sets, "patch the config: /json/pointer=value (repeatable)");
  app.add_option("--max-dmp-error", max_dmp_error, "bound on every stroke's DMP reproduction error / stroke length");
  CLI11_PARSE(app, argc, argv);

  const fs::path dir = data.empty() ? inklearn::bench::installed_hanzi_dir() : fs::path(data);
  if (dir.empty() || !fs::is_directory(dir)) {
    std::cerr << "character_sweep: SKIP: no data folder (give --data, or install hanzi-writer-data with "
                 "scripts/setup-hanzi.sh)\n";
    return kSkip;
  }
  const std::vector<std::string> list = character_list(chars);
  Sweep sweep;
  try {
    const nlohmann::json base = inklearn::bench::patched_config(config, sets);
    for (const auto& hex : list) {
      nlohmann::json line = {{"task", "character"}, {"char", hex}};
      try {
        run_character(base, dir, hex, max_dmp_error, sweep, line);
      } catch (const std::exception& e) {
        line["error"] = e.what();
        sweep.failed.push_back(hex);
      }
      std::printf("%s\n", line.dump().c_str());
      std::fflush(stdout);
    }
  } catch (const std::exception& e) {
    std::cerr << "character_sweep: " << e.what() << "\n";
    return 2;
  }
  print_summary(sweep, list.size(), max_dmp_error);
  return sweep.failed.empty() && sweep.over_bound == 0 ? 0 : 1;
}
