// The options of `inklearn bench` that belong to the study room (see study.hpp): limits,
// --retry-failed, --shard, --summary-only, and the `merge` and `status` subcommands.
#include <CLI/CLI.hpp>

#include "cli/number_checks.hpp"
#include "inklearn/core/errors.hpp"
#include "inklearn/host/study.hpp"

namespace inklearn::host::study {

void add_bench_options(CLI::App& bench, StudyOptions& o) {
  bench.add_flag("--retry-failed", o.retry_failed, "With --resume: run the failed runs again");
  bench
      .add_option("--run-timeout", o.run_seconds,
                  "Seconds one run may take before its worker is killed (default: the study's limits.run_seconds, "
                  "600; 0 = no limit)")
      ->check(cli::finite_number(true, " (seconds; 0 = no limit)"));
  bench
      .add_option("--run-memory", o.run_memory_mb,
                  "MiB of address space a run may add (default: the study's limits.run_memory_mb, 4096; 0 = none; "
                  "else at least " +
                      std::to_string(kMinRunMemoryMb) + ")")
      ->transform(cli::whole_number(0, " (MiB; 0 = no limit)"));
  bench.add_option("--shard", o.shard, "Run only slice I of N (I/N, from 1); `bench merge` joins the slices");
  bench.add_flag("--summary-only", o.summary_only, "Run nothing: write the summary of a folder holding every run");
  bench.add_flag("--slurm", o.slurm, "Submit the study to Slurm as job arrays and a summary job (docs/studies.md)");
  // The options that only mean something with --slurm; given without it, run_study refuses them.
  std::vector<CLI::Option*> slurm_only{
      bench
          .add_option("--runs-per-task", o.runs_per_task,
                      "--slurm: runs per array task (default: from the cluster size)")
          ->transform(cli::whole_number(1)),
      bench
          .add_option("--max-array", o.max_array, "--slurm: tasks per job array (default: the cluster's MaxArraySize)")
          ->transform(cli::whole_number(1)),
      bench.add_option("--partition", o.partition, "--slurm: the partition to run in"),
      bench.add_option("--time", o.time_limit, "--slurm: time limit of each task (sbatch --time)"),
      bench.add_option("--cpus-per-task", o.cpus_per_task, "--slurm: CPUs of each task, its --jobs (default: --jobs)")
          ->transform(cli::whole_number(1)),
      bench.add_flag("--no-wait", o.no_wait, "--slurm: submit and return instead of waiting for the summary")};
  bench.parse_complete_callback([&o, slurm_only] {
    o.slurm_options_given.clear();
    for (const CLI::Option* opt : slurm_only)
      if (opt->count() > 0) o.slurm_options_given.push_back(opt->get_name());
  });
  bench
      .add_option("--slurm-task", o.slurm_task,
                  "Run one task of a Slurm submission (MANIFEST:INDEX; the job scripts use it)")
      ->group("");
  // `bench merge` and `bench status` take folders, not a study: the study and --out become optional
  // here and run_bench checks them.
  bench.get_option("study")->required(false);
  bench.get_option("--out")->required(false);
  bench.require_subcommand(0, 1);
  CLI::App* merge = bench.add_subcommand("merge", "Join folders of one study (shards) into --out with its summary");
  merge->add_option("dirs", o.dirs, "Study folders (shards of one study)")->required();
  merge->add_option("--out", o.out, "New folder for the merged study")->required();
  merge->add_flag("--force", o.force, "Replace an existing --out (never one of the folders merged)");
  merge->callback([&o] { o.action = "merge"; });
  CLI::App* status =
      bench.add_subcommand("status", "How many runs of a study folder are done, failed, pending, running");
  status->add_option("dir", o.dirs, "Study folder")->required()->expected(1);
  status->callback([&o] { o.action = "status"; });
}

void run_bench(const StudyOptions& o, std::ostream& out, std::ostream& err) {
  if (o.action == "merge") return merge_studies(o.dirs, o.out, o.plugin_dirs, out, o.force);
  if (o.action == "status") return study_status(o.dirs.front(), out);
  if (o.study_file.empty()) throw ConfigError("bench: name a study file (inklearn bench STUDY.json --out DIR)");
  if (o.out.empty()) throw ConfigError("bench: --out is required (the study folder)");
  run_study(o, out, err);
}

}  // namespace inklearn::host::study
