// The farm recipe as scripts (see farm.h). Every path in a script is absolute, so a script runs
// the same from any folder and on any node that sees the same files.
#include "pipeline/farm.h"

#include <filesystem>
#include <sstream>

#include "base/atomic_file.h"
#include "pipeline/global.h"

namespace pipeline {
namespace fs = std::filesystem;

namespace {

std::string q(const std::string& s) { return shell_quote(s); }

// The lines every script starts with: the interpreter and what the script is.
std::string header(const FarmSpec& spec, const std::string& what) {
  return "#!/bin/bash\n# " + what + "\n# Written by `rigmap farm " + spec.scheduler + "` for " +
         spec.job + " (" + std::to_string(spec.shards) + " shards).\n";
}

std::string rigmap_run(const FarmSpec& spec, const std::string& stage) {
  return q(spec.rigmap) + " run " + q(spec.job) + " -o " + q(spec.out_dir) + " --stage " + stage +
         (spec.inputs_under.empty() ? "" : " --inputs-under " + q(spec.inputs_under));
}

std::string rigmap_encode(const FarmSpec& spec) {
  return q(spec.rigmap) + " encode " + q(spec.out_dir) + " -o " +
         q((fs::path(spec.out_dir) / spec.video).string()) + " --crf " + std::to_string(spec.crf) +
         " --preset " + q(spec.preset) + (spec.codec == "h264" ? "" : " --codec " + q(spec.codec));
}

// One sbatch script: its #SBATCH lines, then the command (exec'd, so its exit code is the job's).
std::string sbatch_script(const FarmSpec& spec, const std::string& what, const std::string& step,
                          const std::string& log, const std::string& extra,
                          const std::string& command) {
  std::ostringstream s;
  s << header(spec, what);
  s << "#SBATCH --job-name=" << spec.name << "-" << step << "\n";
  s << "#SBATCH --output=" << (fs::path(farm_log_dir(spec)) / log).string() << "\n";
  s << "#SBATCH --open-mode=append\n";  // a requeued task adds to its log
  if (!spec.partition.empty()) s << "#SBATCH --partition=" << spec.partition << "\n";
  if (spec.cpus_per_task > 0) s << "#SBATCH --cpus-per-task=" << spec.cpus_per_task << "\n";
  s << extra;
  s << "# One worker thread per CPU the task was given (results do not depend on the count).\n"
       "if [ -n \"${SLURM_CPUS_PER_TASK:-}\" ]; then export RIGMAP_THREADS=$SLURM_CPUS_PER_TASK; "
       "fi\n";
  s << "echo \"rigmap farm: " << step
    << " on $(hostname -s), job ${SLURM_JOB_ID:-?}, $(date -u "
       "+%FT%TZ)\"\n";
  s << "exec " << command << "\n";
  return s.str();
}

// `deps=afterok:R_0:R_1:...`: a dependency on every render task by itself (after a requeue,
// Slurm re-tests these; a dependency on the whole array keeps the cancelled task's failure).
std::string every_task_dependency(const FarmSpec& spec) {
  return "deps=afterok\nfor i in $(seq 0 " + std::to_string(spec.shards - 1) +
         "); do deps+=\":${render}_$i\"; done\n";
}

// Records the job ids for requeue.sh, atomically (a temporary file renamed).
std::string record_ids(const std::string& env) {
  return "printf 'fit=%s\\nrender=%s\\nencode=%s\\n' \"$fit\" \"$render\" \"$encode\" >" +
         q(env + ".tmp") + "\nmv -f " + q(env + ".tmp") + " " + q(env) + "\n";
}

const std::string kSbatch = "sbatch --parsable ";  // prints "id" or "id;cluster"

std::string submit_script(const FarmSpec& spec) {
  const std::string dir = farm_script_dir(spec);
  std::ostringstream s;
  s << header(spec,
              "Submits the recipe: fit, the render array (afterok on fit), encode "
              "(afterok on the array). Prints the job ids and records them in jobs.env.");
  s << "set -euo pipefail\n";
  s << "command -v sbatch >/dev/null || { echo \"rigmap farm: sbatch is not on PATH (Slurm's "
       "client "
       "commands submit the scripts)\" >&2; exit 3; }\n";
  s << "fit=$(" << kSbatch << q(dir + "/fit.sbatch") << "); fit=${fit%%;*}\n";
  s << "render=$(" << kSbatch << "--dependency=afterok:$fit " << q(dir + "/render.sbatch")
    << "); render=${render%%;*}\n";
  if (spec.video.empty()) {
    s << "encode=\n";
  } else {
    s << "encode=$(" << kSbatch << "--dependency=afterok:$render " << q(dir + "/encode.sbatch")
      << "); encode=${encode%%;*}\n";
  }
  s << record_ids((fs::path(dir) / "jobs.env").string());
  s << "echo \"fit=$fit render=$render encode=$encode logs=" << farm_log_dir(spec) << "\"\n";
  return s.str();
}

std::string requeue_script(const FarmSpec& spec) {
  const std::string dir = farm_script_dir(spec), env = (fs::path(dir) / "jobs.env").string();
  std::ostringstream s;
  s << header(spec,
              "Reruns render tasks that were cancelled or failed (`requeue.sh 2 5`), "
              "then encode after every task. A rerun task skips its complete frames.");
  s << "set -euo pipefail\n";
  s << "[ $# -gt 0 ] || { echo \"usage: $0 TASK_INDEX...\" >&2; exit 1; }\n";
  s << "source " << q(env) << "\n";
  s << "for i in \"$@\"; do\n"
       "  scontrol requeue \"${render}_$i\"\n"
       "  # Slurm holds a requeued job for a while (its begin time); start it when it can.\n"
       "  scontrol update JobId=\"${render}_$i\" StartTime=now\n"
       "done\n";
  if (!spec.video.empty()) {
    s << every_task_dependency(spec);
    s << "state=$(scontrol show job \"$encode\" -o 2>/dev/null | grep -o 'JobState=[A-Z_]*' "
         "|| true)\n";
    s << "if [ \"$state\" = JobState=PENDING ]; then\n"
         "  scontrol update JobId=\"$encode\" Dependency=\"$deps\"\n"
         "else\n"
         "  encode=$("
      << kSbatch << "--dependency=\"$deps\" " << q(dir + "/encode.sbatch")
      << "); encode=${encode%%;*}\n"
         "fi\n";
  }
  s << record_ids(env);
  s << "echo \"requeued render tasks $*; encode=$encode\"\n";
  return s.str();
}

std::vector<FarmScript> slurm_scripts(const FarmSpec& spec) {
  const std::string n = std::to_string(spec.shards);
  std::vector<FarmScript> out;
  out.push_back({"fit.sbatch", sbatch_script(spec, "The fit stage, once, before the render array.",
                                             "fit", "fit-%j.log", "", rigmap_run(spec, "fit"))});
  out.push_back(
      {"render.sbatch",
       sbatch_script(
           spec, "The render array: shard I of " + n + " in task I.", "render", "render-%A_%a.log",
           "#SBATCH --array=0-" + std::to_string(spec.shards - 1) + "\n",
           rigmap_run(spec, "render") + " --shard \"${SLURM_ARRAY_TASK_ID}/" + n + "\"")});
  if (!spec.video.empty()) {
    out.push_back(
        {"encode.sbatch", sbatch_script(spec, "The video from the frames of every shard.", "encode",
                                        "encode-%j.log", "", rigmap_encode(spec))});
  }
  out.push_back({"requeue.sh", requeue_script(spec)});
  out.push_back({"submit.sh", submit_script(spec)});
  return out;
}

std::vector<FarmScript> shell_scripts(const FarmSpec& spec) {
  const std::string logs = farm_log_dir(spec), n = std::to_string(spec.shards);
  std::ostringstream s;
  s << header(spec, "The recipe on this machine: fit, the " + n +
                        " render shards at once, encode. Rerun it after a failure: complete "
                        "frames are skipped.");
  s << "set -uo pipefail\n";
  s << "logs=" << q(logs) << "\n";
  s << "fail() { echo \"rigmap farm: $1 failed (exit $2), see $3\" >&2; exit \"$2\"; }\n";
  s << rigmap_run(spec, "fit") << " >\"$logs/fit.log\" 2>&1 || fail fit $? \"$logs/fit.log\"\n";
  s << "pids=()\n";
  s << "for i in $(seq 0 " << spec.shards - 1 << "); do\n";
  s << "  " << rigmap_run(spec, "render") << " --shard \"$i/" << n
    << "\" >\"$logs/render-$i.log\" 2>&1 &\n";
  s << "  pids+=($!)\n";
  s << "done\n";
  s << "failed=0\n";
  s << "for i in \"${!pids[@]}\"; do\n";
  s << "  wait \"${pids[$i]}\" || { failed=$?; echo \"rigmap farm: shard $i/" << n
    << " failed (exit $failed), see $logs/render-$i.log\" >&2; }\n";
  s << "done\n";
  s << "[ \"$failed\" = 0 ] || exit \"$failed\"\n";
  if (!spec.video.empty()) {
    s << rigmap_encode(spec) << " >\"$logs/encode.log\" 2>&1 || fail encode $? "
      << "\"$logs/encode.log\"\n";
    s << "echo \"rigmap farm: wrote\" " << q((fs::path(spec.out_dir) / spec.video).string())
      << "\n";
  }
  return {{"run.sh", s.str()}};
}

}  // namespace

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string farm_script_dir(const FarmSpec& spec) {
  return (fs::path(spec.out_dir) / "farm").string();
}
std::string farm_log_dir(const FarmSpec& spec) {
  return (fs::path(spec.out_dir) / "logs").string();
}

std::vector<FarmScript> farm_scripts(const FarmSpec& spec) {
  if (spec.shards < 1)
    throw UsageError("--shards " + std::to_string(spec.shards) + " (expected 1 or more)");
  for (const std::string* p : {&spec.rigmap, &spec.job, &spec.out_dir}) {
    if (!fs::path(*p).is_absolute()) throw UsageError("farm: '" + *p + "' is not an absolute path");
  }
  if (spec.scheduler == "slurm") return slurm_scripts(spec);
  if (spec.scheduler == "shell") return shell_scripts(spec);
  throw UsageError("farm: scheduler '" + spec.scheduler + "' (expected slurm or shell)");
}

std::vector<std::string> write_farm_scripts(const FarmSpec& spec) {
  const std::vector<FarmScript> scripts = farm_scripts(spec);
  fs::create_directories(farm_script_dir(spec));
  fs::create_directories(farm_log_dir(spec));  // Slurm does not create the folder of --output
  std::vector<std::string> paths;
  for (const FarmScript& script : scripts) {
    const std::string path = (fs::path(farm_script_dir(spec)) / script.file).string();
    rigmap::write_file_atomically(path, [&](std::ostream& out) { out << script.text; });
    fs::permissions(path, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec,
                    fs::perm_options::add);
    paths.push_back(path);
  }
  return paths;
}

}  // namespace pipeline
