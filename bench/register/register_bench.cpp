// register_bench: accuracy, confidence and time of registration::register_prior on test sets made
// from the characters of a data folder (see README.md). One JSON line per task and strength.
#include <algorithm>
#include <cstdio>
#include <ctime>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "char_files.hpp"
#include "inklearn/core/errors.hpp"
#include "inklearn/glyph/glyph.hpp"
#include "inklearn/glyph/package.hpp"
#include "inklearn/registration/registration.hpp"
#include "inklearn/registration/synth.hpp"

namespace reg = inklearn::registration;
using inklearn::glyph::Glyph;

namespace {

struct Character {
  std::string hex;
  Glyph glyph;
};

// Thread CPU time in ms: the machine may be shared, and wall time then counts the others' work.
double cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

// register_prior with its thread CPU time.
reg::Result timed_register(const Glyph& prior, const inklearn::GrayImage& image, const reg::Options& options,
                           double& cpu) {
  const double t0 = cpu_ms();
  reg::Result r = reg::register_prior(prior, image, options);
  cpu = cpu_ms() - t0;
  return r;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto i = static_cast<std::size_t>(pos);
  const double f = pos - static_cast<double>(i);
  return i + 1 < v.size() ? (1 - f) * v[i] + f * v[i + 1] : v[i];
}

// Scores of one registration against its ground truth.
struct Scores {
  double ink_right = 0;
  std::vector<double> distances;  // px, every registered median point to its true median
  int strokes = 0;
  int direction_right = 0;
};

Scores score(const reg::Result& r, const reg::Sample& truth) {
  Scores s;
  int ink = 0;
  int right = 0;
  for (std::size_t i = 0; i < truth.labels.size(); ++i) {
    if (truth.labels[i] < 0) continue;
    ++ink;
    right += r.labels[i] == truth.labels[i];
  }
  s.ink_right = ink ? static_cast<double>(right) / ink : 1.0;
  for (std::size_t k = 0; k < r.medians.size(); ++k) {
    const Eigen::MatrixXd& m = r.medians[k];
    const Eigen::MatrixXd& t = truth.medians[k];
    for (Eigen::Index i = 0; i < m.rows(); ++i) {
      s.distances.push_back(inklearn::glyph::distance_to_polyline(t, m.row(i).transpose()));
    }
    const Eigen::RowVector2d rs = m.row(0), re = m.row(m.rows() - 1);
    const Eigen::RowVector2d ts = t.row(0), te = t.row(t.rows() - 1);
    ++s.strokes;
    s.direction_right += (rs - ts).norm() + (re - te).norm() < (rs - te).norm() + (re - ts).norm();
  }
  return s;
}

// Sums over the characters of one task.
struct Tally {
  std::vector<double> ink_right, char_median_px, all_px, ms, cpu, confidence;
  int strokes = 0, direction_right = 0, accepted = 0, runs = 0;

  void add(const reg::Result& r, double cpu_ms, const Scores* s) {
    ++runs;
    cpu.push_back(cpu_ms);
    accepted += r.accepted;
    ms.push_back(r.timings.total_ms);
    confidence.push_back(r.confidence.score);
    if (!s) return;
    ink_right.push_back(s->ink_right);
    char_median_px.push_back(quantile(s->distances, 0.5));
    all_px.insert(all_px.end(), s->distances.begin(), s->distances.end());
    strokes += s->strokes;
    direction_right += s->direction_right;
  }

  nlohmann::json json() const {
    nlohmann::json j;
    j["characters"] = runs;
    j["accepted_share"] = runs ? static_cast<double>(accepted) / runs : 0.0;
    j["confidence_p05"] = quantile(confidence, 0.05);
    j["confidence_median"] = quantile(confidence, 0.5);
    j["confidence_p95"] = quantile(confidence, 0.95);
    j["time_median_ms"] = quantile(ms, 0.5);
    j["time_p90_ms"] = quantile(ms, 0.9);
    j["cpu_median_ms"] = quantile(cpu, 0.5);
    j["cpu_p90_ms"] = quantile(cpu, 0.9);
    if (!ink_right.empty()) {
      double sum = 0;
      for (double v : ink_right) sum += v;
      j["ink_right_mean"] = sum / static_cast<double>(ink_right.size());
      j["ink_right_p10"] = quantile(ink_right, 0.1);
      j["median_px"] = quantile(all_px, 0.5);
      j["p90_px"] = quantile(all_px, 0.9);
      j["char_median_px_p90"] = quantile(char_median_px, 0.9);
      j["direction_right_share"] = strokes ? static_cast<double>(direction_right) / strokes : 0.0;
      j["strokes"] = strokes;
    }
    return j;
  }
};

struct Run {
  std::vector<Character> chars;
  reg::Options options;
  reg::DeformOptions deform;
  std::uint64_t seed = 1;
  bool per_char = false;
  std::string method;
};

void emit(nlohmann::json j) {
  std::printf("%s\n", j.dump().c_str());
  std::fflush(stdout);
}

void emit_confidence(const char* task, const std::string& hex, const reg::Result& r, double cpu) {
  const reg::Confidence& c = r.confidence;
  emit({{"task", task},
        {"char", hex},
        {"confidence", c.score},
        {"ink_explained", c.ink_explained},
        {"median_on_ink", c.median_on_ink},
        {"weakest_stroke_on_ink", c.weakest_stroke_on_ink},
        {"ink_in_outlines", c.ink_in_outlines},
        {"outlines_on_ink", c.outlines_on_ink},
        {"global_on_ink", c.global_on_ink},
        {"displacement_px", c.displacement_px},
        {"cpu_ms", cpu}});
}

void task_deformed(const Run& run, double strength) {
  reg::DeformOptions d = run.deform;
  d.strength = strength;
  Tally tally;
  for (std::size_t i = 0; i < run.chars.size(); ++i) {
    const reg::Sample sample = reg::another_hand(run.chars[i].glyph, run.seed + i, d);
    double cpu = 0;
    const reg::Result r = timed_register(run.chars[i].glyph, sample.image, run.options, cpu);
    const Scores s = score(r, sample);
    tally.add(r, cpu, &s);
    if (run.per_char) {
      emit_confidence("deformed_char", run.chars[i].hex, r, cpu);
      emit({{"task", "deformed_char_scores"},
            {"char", run.chars[i].hex},
            {"strength", strength},
            {"ink_right", s.ink_right},
            {"median_px", quantile(s.distances, 0.5)},
            {"points_ms", r.timings.points_ms},
            {"global_ms", r.timings.global_ms},
            {"nonrigid_ms", r.timings.nonrigid_ms},
            {"strokes_ms", r.timings.strokes_ms},
            {"labels_ms", r.timings.labels_ms},
            {"affine_it", r.affine_iterations},
            {"nonrigid_it", r.nonrigid_iterations}});
    }
  }
  nlohmann::json j = tally.json();
  j["task"] = "deformed";
  j["method"] = run.method;
  j["strength"] = strength;
  j["size"] = d.image_size;
  emit(j);
}

// Each character's deformed image against the next character's prior (stroke counts differ or
// not): all should be refused.
void task_wrong(const Run& run) {
  Tally tally;
  for (std::size_t i = 0; i < run.chars.size(); ++i) {
    const reg::Sample sample = reg::another_hand(run.chars[i].glyph, run.seed + i, run.deform);
    const Glyph& other = run.chars[(i + 1) % run.chars.size()].glyph;
    double cpu = 0;
    const reg::Result r = timed_register(other, sample.image, run.options, cpu);
    tally.add(r, cpu, nullptr);
    if (run.per_char) emit_confidence("wrong_char", run.chars[i].hex, r, cpu);
  }
  nlohmann::json j = tally.json();
  j["task"] = "wrong_prior";
  j["method"] = run.method;
  j["refused_share"] = 1.0 - j["accepted_share"].get<double>();
  emit(j);
}

void task_font(const Run& run) {
  const auto font = reg::lxgw_wenkai_font();
  Tally tally;
  for (std::size_t i = 0; i < run.chars.size(); ++i) {
    const long cp = std::stol(run.chars[i].hex, nullptr, 16);
    reg::FontOptions f;
    f.image_size = run.deform.image_size;
    const inklearn::GrayImage image = reg::render_font(inklearn::glyph::utf8_of(cp), font, run.seed + i, f);
    double cpu = 0;
    const reg::Result r = timed_register(run.chars[i].glyph, image, run.options, cpu);
    tally.add(r, cpu, nullptr);
    if (run.per_char) {
      emit_confidence("font_char", run.chars[i].hex, r, cpu);
    }
  }
  nlohmann::json j = tally.json();
  j["task"] = "font_lxgw_wenkai";
  j["method"] = run.method;
  emit(j);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Measure the registration of a character's prior to deformed and font images"};
  std::string data;
  std::vector<std::string> tasks{"deformed", "wrong", "font"};
  std::vector<double> strengths{1.0};
  int every = 1;
  Run run;
  app.add_option("--data", data, "folder of hanzi-writer-data documents, or @hanzi-writer-data")->required();
  app.add_option("--tasks", tasks, "deformed, wrong, font");
  app.add_option("--strengths", strengths, "deformation strengths of the deformed task");
  app.add_option("--every", every, "take every N-th character")->check(CLI::Range(1, 1000000));
  app.add_option("--seed", run.seed, "seed of the first character's deformation");
  app.add_option("--size", run.deform.image_size, "image side in px");
  app.add_flag("--per-char", run.per_char, "also one line per character");
  app.add_option("--method", run.method, "a name for this option set, copied to the output");
  app.add_option("--image-points", run.options.image_points);
  app.add_option("--prior-points", run.options.prior_points);
  app.add_option("--control-points", run.options.control_points);
  app.add_option("--beta", run.options.nonrigid.beta);
  app.add_option("--lambda", run.options.nonrigid.lambda);
  app.add_option("--rank-tolerance", run.options.nonrigid.rank_tolerance);
  app.add_option("--nonrigid-iterations", run.options.nonrigid.cpd.max_iterations);
  app.add_option("--sigma2-min", run.options.nonrigid.cpd.sigma2_min,
                 "floor of the non-rigid sigma^2 (units: image side^2)");
  app.add_option("--affine-iterations", run.options.affine.max_iterations);
  app.add_option("--stroke-iterations", run.options.stroke_iterations);
  app.add_option("--min-confidence", run.options.min_confidence);
  app.add_option("--max-anisotropy", run.options.max_anisotropy);
  bool affine_only = false;
  app.add_flag("--affine-only", affine_only, "skip the non-rigid step");
  CLI11_PARSE(app, argc, argv);
  run.options.use_nonrigid = !affine_only;
  try {
    const auto files =
        inklearn::bench::list_characters(inklearn::glyph::resolve_data_dir(data, std::filesystem::current_path()));
    for (std::size_t i = 0; i < files.size(); i += static_cast<std::size_t>(every)) {
      run.chars.push_back({files[i].hex, inklearn::glyph::load_glyph(files[i].json)});
    }
    if (run.chars.empty()) throw inklearn::DataError("no character documents in " + data);
    for (const std::string& t : tasks) {
      if (t == "deformed") {
        for (double s : strengths) task_deformed(run, s);
      } else if (t == "wrong") {
        task_wrong(run);
      } else if (t == "font") {
        task_font(run);
      } else {
        throw inklearn::DataError("unknown task " + t + " (deformed, wrong, font)");
      }
    }
  } catch (const inklearn::Error& e) {
    std::fprintf(stderr, "register_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
