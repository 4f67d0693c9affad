// rigmap.run_job: a job file run by the function `rigmap run` runs it with
// (pipeline::run_job_file: the job read, run and checked), with a progress callback (a check's
// fail: exit 4 there, rigmap.DifferenceFound here).
#include <cstdio>
#include <memory>

#include "bindings.h"
#include "pipeline/report.h"
#include "pipeline/run_job.h"

namespace rigmap_python {

namespace {

// quiet=False: the command's lines on stderr, its progress as plain lines there (a log).
class StderrReporter : public pipeline::Reporter {
 public:
  void note(const std::string& line) override { std::fprintf(stderr, "%s\n", line.c_str()); }
  void result(const std::string& line) override { std::fprintf(stderr, "%s\n", line.c_str()); }
  std::unique_ptr<pipeline::ProgressMeter> progress(const std::string&, int64_t,
                                                    const std::string&) override {
    return nullptr;  // the progress callback reports progress
  }
};

void run_job(const Path& path, const Path& out_dir, const std::string& stage,
             const std::string& frames, const std::string& shard, int every, bool force,
             const Path& inputs_under, bool quiet,
             const std::function<void(const std::string&, int64_t, int64_t)>& progress) {
  pipeline::RunOptions options;
  options.out_dir = out_dir;
  options.stage = stage;
  options.force = force;
  options.global.quiet = quiet;
  static StderrReporter stderr_reporter;
  options.global.reporter = &stderr_reporter;
  if (!frames.empty()) pipeline::parse_frame_range(frames, options.selection);
  if (!shard.empty()) pipeline::parse_shard(shard, options.selection);
  if (every < 1) throw rigmap::InputError("every", 0, 0, "expected a number >= 1");
  options.selection.every = every;
  if (progress) {
    options.progress = [&progress](const std::string& what, int64_t done, int64_t total) {
      py::gil_scoped_acquire acquire;
      progress(what, done, total);
    };
  }
  py::gil_scoped_release release;
  pipeline::run_job_file(path, options, inputs_under);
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
