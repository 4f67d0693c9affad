#pragma once
// Confinement of a job written by someone else: where it may write (relative paths inside the
// output folder, nothing through a symbolic link leading out), what it may read (everything
// under --inputs-under, when given), and whether the output folders can be written at all. All
// of it is checked before any work. See docs/jobs.md, "Running jobs from others".

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "job.h"

namespace cli {

// Problems with the outputs the job names (outputs.*): an absolute path, a ".." component, a
// path that resolves outside `out_dir` through a symbolic link, a file where a folder must be
// (or a folder where a file must be). Each names the key and the path. Appended to `problems`.
void collect_output_problems(const JobSpec& job, const std::string& out_dir,
                             std::vector<std::string>& problems);

// With job.inputs_under set: every input the job names (sequences, rigs and the meshes a rig
// names, examples, data_root, video) must resolve under it; problems appended, nothing outside
// read.
void collect_input_problems(const JobSpec& job, std::vector<std::string>& problems);

// The pre-flight of `rigmap run` for `stage` (fit, render, all): throws UsageError (exit 2)
// listing the output problems above, then StageError (exit 3) naming the first folder that
// cannot be created or written (the output folder, each output's folder). Creates nothing and
// leaves nothing behind.
// `extra_folders`: more folders the command writes inside the output folder, as (what, name),
// checked the same way (`rigmap farm`: its scripts and logs folders).
void check_job_outputs(const JobSpec& job, const std::string& out_dir, const std::string& stage,
                       const std::vector<std::pair<std::string, std::string>>& extra_folders = {});

// A check for rig::LoadOptions::check_read: refuses (InputError) a path that does not resolve
// under `root`. Empty when root is "".
std::function<void(const std::string&)> read_guard(const std::string& root);

// `rigmap encode`: the frames folder and pattern that clip.json names stay inside `dir` (exit 2
// otherwise), and the video's folder can be written (exit 3 otherwise).
void check_encode_paths(const std::string& dir, const std::string& frames_dir,
                        const std::string& pattern, const std::string& out_path);

}  // namespace cli
