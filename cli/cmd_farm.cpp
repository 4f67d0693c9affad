// rigmap subcommands: farm slurm, farm shell (the farm recipe of a job as scripts).
#include <sys/wait.h>

#include <cctype>
#include <cstdio>
#include <filesystem>

#include "commands.h"
#include "executables.h"
#include "pipeline/farm.h"
#include "pipeline/job.h"
#include "pipeline/job_paths.h"

namespace cli {

using pipeline::check_job;
using pipeline::check_job_outputs;
using pipeline::farm_log_dir;
using pipeline::farm_script_dir;
using pipeline::FarmSpec;
using pipeline::JobSpec;
using pipeline::read_job;
using pipeline::shell_quote;
using pipeline::write_farm_scripts;
namespace fs = std::filesystem;

namespace {

struct FarmArgs {
  std::string job, out, partition, rigmap, inputs_under;
  int shards = 0, cpus_per_task = 0;
  bool submit = false;
};

// "rigmap-<output folder name>", reduced to what Slurm and file names take as they are.
std::string job_name(const fs::path& out_dir) {
  std::string name = "rigmap-";
  for (char c : out_dir.filename().string()) {
    const bool ok = std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-';
    name += ok ? c : '_';
  }
  return name;
}

FarmSpec farm_spec(const std::string& scheduler, const FarmArgs& args) {
  JobSpec job = read_job(args.job);  // a bad job fails here, before any script exists
  FarmSpec spec;
  spec.scheduler = scheduler;
  spec.job = fs::absolute(args.job).lexically_normal().string();
  const std::string out = args.out.empty() ? (job.base_dir.empty() ? "." : job.base_dir) : args.out;
  // The checks of `rigmap run`, and the scripts and logs folders too, before a script exists.
  job.inputs_under = args.inputs_under;
  check_job(job);
  check_job_outputs(job, out, "all", {{"farm scripts folder", "farm"}, {"logs folder", "logs"}});
  if (!args.inputs_under.empty())
    spec.inputs_under = fs::absolute(args.inputs_under).lexically_normal().string();
  fs::path out_dir = fs::absolute(out).lexically_normal();
  if (out_dir.filename().empty()) out_dir = out_dir.parent_path();  // no trailing '/'
  spec.out_dir = out_dir.string();
  // The `rigmap` that ran this command (not its render part, which runs farm).
  spec.rigmap = args.rigmap.empty() ? rigmap_executable()
                                    : fs::absolute(args.rigmap).lexically_normal().string();
  if (spec.rigmap.empty()) {
    throw UsageError("farm: cannot tell where this rigmap is (/proc/self/exe): give --rigmap PATH");
  }
  spec.video = job.video;
  spec.codec = job.codec;
  spec.crf = job.crf;
  spec.preset = job.preset;
  spec.shards = args.shards;
  spec.partition = args.partition;
  spec.cpus_per_task = args.cpus_per_task;
  spec.name = job_name(out_dir);
  return spec;
}

// Runs the submit script, passing its output through; its exit status decides ours.
void submit(const std::string& script) {
  std::fflush(stdout);
  FILE* p = popen(("/bin/bash " + shell_quote(script) + " 2>&1").c_str(), "r");
  if (p == nullptr) throw StageError("farm: cannot run " + script);
  char line[4096];
  while (std::fgets(line, sizeof line, p) != nullptr) std::fputs(line, stdout);
  const int status = pclose(p);
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128;
  if (code != 0) {
    throw StageError("farm: " + script + " failed (exit " + std::to_string(code) +
                     "); nothing after the failed sbatch was submitted");
  }
}

void add_farm_subcommand(CLI::App* farm, const std::string& scheduler, const std::string& help,
                         const GlobalOptions& global) {
  auto args = std::make_shared<FarmArgs>();
  CLI::App* cmd = farm->add_subcommand(scheduler, help);
  cmd->add_option("job", args->job, "The job file (JSON; see docs/jobs.md)")->required();
  cmd->add_option("--shards", args->shards, "Number of render shards (tasks)")
      ->required()
      ->check(CLI::Range(1, 100000));
  cmd->add_option("-o,--output", args->out,
                  "The run's output folder (default: the job file's folder); the scripts go to "
                  "DIR/farm, the logs to DIR/logs");
  cmd->add_option("--inputs-under", args->inputs_under,
                  "Refuse the job unless every input resolves under this folder; the scripts run "
                  "each step with it (see rigmap run --inputs-under)");
  cmd->add_option("--rigmap", args->rigmap,
                  "The rigmap executable the scripts run (default: this one, by absolute path)");
  if (scheduler == "slurm") {
    cmd->add_option("--partition", args->partition, "Slurm partition (default: the cluster's)");
    cmd->add_option("--cpus-per-task", args->cpus_per_task,
                    "CPUs per task (sbatch --cpus-per-task; rigmap runs that many threads)")
        ->check(CLI::PositiveNumber);
    cmd->add_flag("--submit", args->submit,
                  "Submit the scripts with sbatch and print the job ids (DIR/farm/submit.sh)");
  }
  cmd->callback([args, scheduler, &global] {
    const FarmSpec spec = farm_spec(scheduler, *args);
    const std::vector<std::string> paths = write_farm_scripts(spec);
    if (!global.quiet) {
      std::printf("farm: wrote");
      for (const std::string& p : paths) std::printf(" %s", fs::path(p).filename().c_str());
      std::printf(" in %s (logs in %s)\n", farm_script_dir(spec).c_str(),
                  farm_log_dir(spec).c_str());
      if (!args->submit) std::printf("farm: run %s\n", paths.back().c_str());
    }
    if (args->submit) submit(paths.back());
  });
}

}  // namespace

void add_farm_commands(CLI::App& app, const GlobalOptions& global) {
  CLI::App* farm = app.add_subcommand(
      "farm",
      "Write the farm recipe of a job as scripts: the fit stage once, N render shards after it, "
      "`rigmap encode` after every shard, each logging into the output folder.");
  farm->require_subcommand(1);
  add_farm_subcommand(farm, "slurm",
                      "Slurm batch scripts: fit.sbatch, render.sbatch (a job array, afterok on "
                      "the fit), encode.sbatch (afterok on the array), submit.sh (prints and "
                      "records the job ids), requeue.sh TASK... (reruns tasks, then encode)",
                      global);
  add_farm_subcommand(farm, "shell",
                      "One plain script for one machine (run.sh): fit, every shard at once, "
                      "encode; it stops with the failed step's exit code and log",
                      global);
}

}  // namespace cli
