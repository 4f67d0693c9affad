#pragma once
// The farm recipe of a job written out as scripts: the fit stage once, N render shards after it,
// and `rigmap encode` after every shard, each step logging into the run's output folder. Two
// schedulers: "slurm" (sbatch scripts chained with afterok dependencies, a submit script that
// records the job ids, a requeue script for shards that were cancelled or failed) and "shell"
// (the same three steps as one plain script for one machine).

#include <string>
#include <vector>

namespace pipeline {

struct FarmSpec {
  std::string scheduler = "slurm";  // "slurm" or "shell"
  std::string rigmap;               // absolute path of the rigmap executable the scripts run
  std::string job;                  // absolute path of the job file
  std::string out_dir;              // absolute output folder of the run
  std::string video;                // the video's file name inside out_dir ("" = no encode step)
  std::string codec = "h264";       // the job's codec and x264 settings, for `rigmap encode`
  int crf = 20;
  std::string preset = "veryfast";
  int shards = 1;
  std::string partition;     // Slurm partition ("" = the cluster's default)
  int cpus_per_task = 0;     // Slurm --cpus-per-task (0 = the cluster's default)
  std::string name;          // job name prefix: letters, digits, '.', '_', '-'
  std::string inputs_under;  // absolute: each `rigmap run` gets --inputs-under it ("" = none)
};

struct FarmScript {
  std::string file;  // file name inside out_dir/farm
  std::string text;
};

// Where the scripts go and where their steps log.
std::string farm_script_dir(const FarmSpec& spec);  // out_dir/farm
std::string farm_log_dir(const FarmSpec& spec);     // out_dir/logs

// The scripts of `spec.scheduler`; the one to run (submit.sh, or run.sh for the shell) comes last.
// Throws UsageError for a scheduler it does not know, shards < 1, or a relative path.
std::vector<FarmScript> farm_scripts(const FarmSpec& spec);

// Writes farm_scripts(spec) into farm_script_dir (each atomically, executable) and creates the
// log folder. Returns the written paths in the same order.
std::vector<std::string> write_farm_scripts(const FarmSpec& spec);

// A string as one word for bash: in single quotes, with any quote escaped.
std::string shell_quote(const std::string& s);

}  // namespace pipeline
