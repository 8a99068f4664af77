// The command line of `inklearn` (CLI11): parses arguments and dispatches to commands.hpp.
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <iostream>
#include <ostream>

#include "cli/number_checks.hpp"
#include "inklearn/core/errors.hpp"
#include "inklearn/host/commands.hpp"
#include "inklearn/host/compare.hpp"
#include "inklearn/host/progress.hpp"
#include "inklearn/host/report.hpp"
#include "inklearn/host/study.hpp"
#include "inklearn/host/version.hpp"

namespace inklearn::host {
namespace {

struct Args {
  PathList plugin_paths;
  bool json = false;
  bool force = false;
  bool quiet = false;
  std::string id;
  std::string schema = "config";
  std::filesystem::path file;
  std::filesystem::path out;
  std::vector<std::string> params;
  FitOptions fit;
  CompareOptions compare;
  study::StudyOptions bench;
  std::filesystem::path bench_data;
  bool bench_report = false;
  report::ReportOptions report_options;
};

void print_report(const report::ReportResult& r, std::ostream& out, std::ostream& err) {
  for (const auto& note : r.notes) err << "inklearn: note: " << note << "\n";
  out << "report: " << r.file.string() << " (" << (r.bytes + 512) / 1024 << " KiB, " << r.seconds << " s)\n";
}

void add_plugin_path(CLI::App* cmd, Args& a) {
  cmd->add_option("--plugin-path", a.plugin_paths,
                  "Extra folder with inklearn_plugin_*.so (repeatable); searched "
                  "before the default path (<exe>/../lib/inklearn/plugins, "
                  "$INKLEARN_PLUGIN_PATH)");
}

std::string one_paragraph(std::string message) {
  while (!message.empty() && (message.back() == '\n' || message.back() == ' ')) message.pop_back();
  return message;
}

// The subcommands, kept to dispatch on the one that was parsed.
struct Commands {
  CLI::App *plugins = nullptr, *describe = nullptr, *schema = nullptr, *validate = nullptr;
  CLI::App *run = nullptr, *fit = nullptr, *compare = nullptr, *bench = nullptr, *report_cmd = nullptr;
};

// plugins, describe, schema, validate: looking at plugins and files without running anything.
void add_inspection_commands(CLI::App& app, Args& a, Commands& c) {
  c.plugins =
      app.add_subcommand("plugins", "List the plugins found (id, kind, version, summary, file) and rejected files");
  c.plugins->add_flag("--json", a.json, "Print JSON instead of text");
  add_plugin_path(c.plugins, a);

  c.describe = app.add_subcommand("describe", "Show a plugin: kind, version, file, summary, every parameter");
  c.describe->add_option("id", a.id, "Plugin id")->required();
  c.describe->add_flag("--json", a.json, "Print JSON instead of text");
  add_plugin_path(c.describe, a);

  c.schema = app.add_subcommand("schema",
                                "Print a JSON Schema: a plugin's parameters, or a document format "
                                "(config, fit-result, lasa-metrics, lasa-summary, resolved-config)");
  c.schema->add_option("name", a.id, "Plugin id or document format")->required();
  add_plugin_path(c.schema, a);

  c.validate =
      app.add_subcommand("validate", "Check a config or a study (schema, plugins, parameters) without running it");
  c.validate->add_option("file", a.file, "Config file (or a document, with --schema)")->required();
  c.validate->add_option("--schema", a.schema, "Validate against this document schema instead of as a config")
      ->capture_default_str();
  add_plugin_path(c.validate, a);
}

// run, fit, compare: one pipeline, one fit, one pair of images.
void add_run_commands(CLI::App& app, Args& a, Commands& c) {
  c.run = app.add_subcommand("run", "Validate a config and run its pipeline into a results folder");
  c.run->add_option("config", a.file, "Config file")->required();
  c.run->add_option("--out", a.out, "Results folder (written atomically)")->required();
  c.run->add_flag("--force", a.force, "Replace an existing results folder");
  c.run->add_flag("-q,--quiet", a.quiet, "No progress lines on stderr");
  add_plugin_path(c.run, a);

  c.fit = app.add_subcommand("fit",
                             "Fit a mixture-model plugin on a CSV point set; writes DIR/mixture.json "
                             "(and with --figures DIR/components.png, DIR/em_trace.png)");
  c.fit->add_option("--plugin", a.fit.plugin_id, "Mixture-model plugin id")->required();
  c.fit->add_option("--data", a.fit.data, "Points: comma-separated numbers, one point per row, optional header")
      ->required();
  c.fit->add_option("--param", a.params, "Plugin parameter key=value (value as JSON, else a string); repeatable");
  c.fit->add_option("--out", a.fit.out, "Output folder")->required();
  c.fit->add_option("--seed", a.fit.seed, "Run seed")->capture_default_str()->transform(cli::whole_number(0));
  c.fit->add_flag("--figures", a.fit.figures,
                  "Also write components.png (2-D points: samples coloured by component, "
                  "each axis with its 1- and 3-sigma bands) and em_trace.png (log-likelihood "
                  "per iteration)");
  c.fit->add_flag("--force", a.fit.force, "Replace an existing output folder");
  c.fit->add_flag("-q,--quiet", a.quiet, "No progress lines on stderr");
  add_plugin_path(c.fit, a);

  c.compare = app.add_subcommand("compare",
                                 "Every image-quality metric (metric plugins) for a reference image "
                                 "(the demonstration) and a test image (the rendering)");
  c.compare->add_option("reference", a.compare.reference, "Reference image (PNG, ...; converted to 8-bit gray)")
      ->required();
  c.compare->add_option("test", a.compare.test, "Test image, same size")->required();
  c.compare
      ->add_option("--metrics", a.compare.metrics, "Metric plugin ids, comma-separated (default: every metric plugin)")
      ->delimiter(',');
  c.compare->add_flag("--json", a.compare.json, "Print JSON instead of text");
  add_plugin_path(c.compare, a);
}

// bench and report: comparison studies and their pages.
void add_study_commands(CLI::App& app, Args& a, Commands& c) {
  c.bench = app.add_subcommand("bench",
                               "Run a comparison study (items x variants x seeds) into a folder: "
                               "runs.jsonl, summary.md, summary.csv, figures (docs/studies.md)");
  c.bench->add_option("study", a.bench.study_file, "Study file")->required();
  c.bench->add_option("--out", a.bench.out, "Study folder")->required();
  c.bench->add_option("--data", a.bench_data, "Run the study on the items of this folder instead");
  c.bench->add_option("--jobs", a.bench.jobs, "Runs in parallel")
      ->capture_default_str()
      ->transform(cli::whole_number(1));
  c.bench->add_flag("--resume", a.bench.resume, "Continue the study in --out: skip the runs already in runs.jsonl");
  c.bench
      ->add_option("--stop-after", a.bench.stop_after,
                   "Stop after this many new runs, before the summary (0 = no limit)")
      ->transform(cli::whole_number(0, " (0 = no limit)"));
  c.bench->add_flag("-q,--quiet", a.bench.quiet, "No progress on stderr");
  c.bench->add_flag("--report", a.bench_report,
                    "Also write DIR/report.html (inklearn report), even when stopped early");
  study::add_bench_options(*c.bench, a.bench);
  add_plugin_path(c.bench, a);

  c.report_cmd = app.add_subcommand("report",
                                    "Write one self-contained HTML page for a study folder: summary tables, "
                                    "distributions, items with thumbnails, runs, failures (docs/report.md)");
  c.report_cmd->add_option("dir", a.report_options.study_dir, "Study folder (written by inklearn bench)")->required();
  c.report_cmd->add_option("--out", a.report_options.out, "The page (default DIR/report.html)");
  c.report_cmd
      ->add_option("--inline-units", a.report_options.inline_units,
                   "Units (item x seed) whose thumbnails and run details go into the page; the others' pictures "
                   "load from the run folders beside it")
      ->capture_default_str()
      ->transform(cli::whole_number(0));
}

// The --param assignments of `fit` into `into`; a key given twice is an error (the later one
// would silently win).
void parse_params(const std::vector<std::string>& assignments, nlohmann::json& into) {
  for (const auto& text : assignments) {
    nlohmann::json one = nlohmann::json::object();
    parse_param_assignment(text, one);
    const std::string& key = one.begin().key();
    if (into.contains(key))
      throw ConfigError("--param " + key + ": the parameter is given twice ('" + key + "=" + into[key].dump() +
                        "' and '" + text + "'); give each parameter once");
    into[key] = one.begin().value();
  }
}

// Runs the parsed subcommand. \throws what the command throws.
void dispatch(const Commands& c, Args& a, std::ostream& out, std::ostream& err) {
  StreamProgress progress(err, a.quiet);
  // A --plugin-path that is no folder would load nothing, silently; `plugins` lists it among the
  // rejected files instead (it is the command that shows what the search path finds).
  if (!c.plugins->parsed()) require_plugin_folders(a.plugin_paths);
  if (c.plugins->parsed())
    list_plugins(a.plugin_paths, a.json, out);
  else if (c.describe->parsed())
    describe_plugin(a.id, a.plugin_paths, a.json, out);
  else if (c.schema->parsed())
    print_schema(a.id, a.plugin_paths, out);
  else if (c.validate->parsed() && a.schema == "config" && study::is_study_file(a.file))
    study::validate_study(a.file, a.plugin_paths, out);
  else if (c.validate->parsed())
    validate_file(a.file, a.schema, a.plugin_paths, out);
  else if (c.run->parsed())
    run_config(a.file, a.out, a.force, a.plugin_paths, progress, out);
  else if (c.fit->parsed()) {
    parse_params(a.params, a.fit.params);
    fit_points(a.fit, a.plugin_paths, progress, out);
  } else if (c.compare->parsed()) {
    compare_images(a.compare, a.plugin_paths, out, err);
  } else if (c.bench->parsed()) {
    a.bench.plugin_dirs = a.plugin_paths;
    if (!a.bench_data.empty()) a.bench.data = a.bench_data;
    a.bench.terminal = &err == &std::cerr && ::isatty(STDERR_FILENO) == 1;
    study::run_bench(a.bench, out, err);
    if (a.bench_report) {
      a.report_options.study_dir = a.bench.out;
      print_report(report::write_report(a.report_options), out, err);
    }
  } else if (c.report_cmd->parsed()) {
    print_report(report::write_report(a.report_options), out, err);
  }
}

}  // namespace

int run_cli(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  CLI::App app{"inklearn: learn robot handwriting from demonstrations with interchangeable plugins.", "inklearn"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("inklearn ") + version() +
                                        (*git_revision() != '\0' ? std::string(" (") + git_revision() + ")" : ""));
  Args a;
  Commands c;
  add_inspection_commands(app, a, c);
  add_run_commands(app, a, c);
  add_study_commands(app, a, c);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e, out, err);  // --help, --version
    // A usage error (an unknown or missing option, a bad value): one error paragraph like every
    // other error, then the hint.
    err << "inklearn: error: " << one_paragraph(e.what()) << "\nRun with --help for more information." << std::endl;
    return 2;
  }
  try {
    dispatch(c, a, out, err);
    return 0;
  } catch (const Error& e) {
    err << "inklearn: error: " << one_paragraph(e.what()) << std::endl;
  } catch (const std::exception& e) {
    err << "inklearn: error: unexpected failure: " << one_paragraph(e.what()) << std::endl;
  }
  return 1;
}

}  // namespace inklearn::host
