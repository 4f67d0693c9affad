// rigmap.run_job: a job file run as `rigmap run` runs it (cli/pipeline.h), with a progress
// callback, and the job's check afterwards (exit 4 there, rigmap.DifferenceFound here).
#include "bindings.h"
#include "diff.h"
#include "job.h"
#include "pipeline.h"

namespace rigmap_python {

namespace {

void run_job(const Path& path, const Path& out_dir, const std::string& stage,
             const std::string& frames, const std::string& shard, int every, bool force,
             const Path& inputs_under, bool quiet,
             const std::function<void(const std::string&, int64_t, int64_t)>& progress) {
  py::gil_scoped_release release;
  cli::JobSpec job = cli::read_job(path);
  job.inputs_under = inputs_under;
  cli::RunOptions options;
  options.out_dir = out_dir.empty() ? (job.base_dir.empty() ? "." : job.base_dir)
                                    : static_cast<const std::string&>(out_dir);
  options.stage = stage;
  options.force = force;
  options.global.quiet = quiet;
  if (!frames.empty()) cli::parse_frame_range(frames, options.selection);
  if (!shard.empty()) cli::parse_shard(shard, options.selection);
  if (every < 1) throw rigmap::InputError("every", 0, 0, "expected a number >= 1");
  options.selection.every = every;
  if (progress) {
    options.progress = [&progress](const std::string& what, int64_t done, int64_t total) {
      py::gil_scoped_acquire acquire;
      progress(what, done, total);
    };
  }
  cli::run_job(job, options);
  if (stage != "fit" && shard.empty()) cli::run_job_check(job, options.out_dir, options.global);
}

}  // namespace

void bind_jobs(py::module_& m) {
  m.def("run_job", &run_job, py::arg("job"), py::arg("out_dir") = "", py::kw_only(),
        py::arg("stage") = "all", py::arg("frames") = "", py::arg("shard") = "",
        py::arg("every") = 1, py::arg("force") = false, py::arg("inputs_under") = "",
        py::arg("quiet") = true, py::arg("progress") = nullptr,
        R"(Runs a job file as `rigmap run JOB -o OUT_DIR` does: the same outputs and manifest.

stage: fit, render or all; frames "A-B", shard "I/N", every N, force, inputs_under as the
command's options. progress(stage, done, total) is called after each fitted method ("fit") and
as frames render ("render"); raising from it stops the job. quiet=False prints the command's
lines on stderr. A job's check that finds a difference raises rigmap.DifferenceFound. Releases
the GIL.)");
}

}  // namespace rigmap_python
