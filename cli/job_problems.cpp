// The checks of a job that read_job() and check_job() run (job.h): every problem, structural or
// not, collected so that a job that cannot run is refused before any work, listing them all.
#include <filesystem>
#include <string>
#include <vector>

#include "commands.h"
#include "diff.h"
#include "frame_selection.h"
#include "job.h"
#include "job_paths.h"
#include "render/audio.h"
#include "render/frame_sink.h"
#include "retarget/method.h"
#include "sequence/error.h"

namespace cli {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const char* const kMethodOptionKeys[] = {"alpha",     "beta",      "gamma",   "degree",
                                         "coef0",     "C",         "epsilon", "tol",
                                         "landmarks", "neighbors", "select",  "smooth"};

[[noreturn]] void throw_problems(const std::string& at, const std::vector<std::string>& problems) {
  std::string msg = at + std::to_string(problems.size()) + " problem" +
                    (problems.size() > 1 ? "s" : "") + " in the job:";
  for (const auto& p : problems) msg += "\n  - " + p;
  throw UsageError(msg);
}

}  // namespace

void collect_job_problems(const JobSpec& job, std::vector<std::string>& problems) {
  auto must_exist = [&](const char* what, const std::string& spec) {
    if (spec.empty() || is_builtin_spec(spec)) return;
    const std::string p = resolve(job, spec);
    std::error_code ec;
    if (!fs::exists(p, ec)) problems.push_back(std::string(what) + " '" + p + "' does not exist");
  };
  if (job.source.empty()) {
    problems.push_back("source.sequence: missing (a performance file or builtin:performance)");
  } else if (is_builtin_spec(job.source) && job.source != "builtin:performance") {
    problems.push_back("source.sequence: unknown built-in '" + job.source +
                       "' (expected builtin:performance)");
  }
  must_exist("source.sequence", job.source);
  must_exist("source.rig", job.source_rig);
  must_exist("source.video", job.source_video);
  if (!job.audio.empty()) {
    const std::string problem = render::audio_problem(resolve(job, job.audio));
    if (!problem.empty()) problems.push_back("source.audio: " + problem);
  }
  if (job.has_audio_offset && job.audio.empty() && job.source_video.empty())
    problems.push_back("source.audio_offset: give source.audio (or source.video) too");
  if (job.character.empty()) problems.push_back("character: missing (a rig)");
  must_exist("character", job.character);
  if (job.suggest_examples > 0) {
    if (job.artist != "builtin:artist") {
      problems.push_back("examples.artist: '" + job.artist +
                         "' is not an artist rigmap has (expected builtin:artist; or give "
                         "examples.file with posed frames)");
    }
    if (job.suggest_examples < 2) problems.push_back("examples.suggest: at least 2 frames");
  } else if (job.examples.empty()) {
    problems.push_back(
        "examples: give examples.file (a frame,<param>,... CSV) or examples.suggest");
  }
  must_exist("examples.file", job.examples);
  must_exist("render.truth", job.truth);
  if (!(job.error_max_mm >= 0.0))
    problems.push_back("render.error_max_mm: expected >= 0 (0: automatic)");
  if (!job.data_root.empty()) must_exist("data_root", job.data_root);
  if (!job.video.empty()) {
    const std::string preset = render::x264_preset_problem(job.preset);
    if (!preset.empty()) problems.push_back("render.preset: " + preset);
  }
  if (job.methods.empty()) problems.push_back("methods: at least one method");
  for (size_t i = 0; i < job.methods.size(); ++i) {
    const auto& m = job.methods[i];
    const std::string where = "methods[" + std::to_string(i) + "]";
    try {
      if (m.name != "auto") retarget::parse_method(m.name);
    } catch (const retarget::InputError&) {
      problems.push_back(
          where + ".name: '" + m.name +
          "' is not a method (expected auto or <solver>-<regularizer>-<kernel>, e.g. "
          "svr-lle-rbf)");
    }
    if (m.options.is_object()) {
      for (auto it = m.options.begin(); it != m.options.end(); ++it) {
        bool known = false;
        for (const char* k : kMethodOptionKeys) known = known || it.key() == k;
        if (!known) problems.push_back(where + ".options." + it.key() + ": unknown option");
      }
      if (m.options.contains("smooth") &&
          !(m.options["smooth"].is_number() && m.options["smooth"].get<double>() >= 0)) {
        problems.push_back(where + ".options.smooth: expected seconds >= 0, found " +
                           m.options["smooth"].dump());
      }
    }
  }
  if (job.width < 16 || job.height < 16 || job.width > 16384 || job.height > 16384) {
    problems.push_back("render.size: " + std::to_string(job.width) + "x" +
                       std::to_string(job.height) + " (expected 16..16384 pixels a side)");
  }
  if (job.crf < 0 || job.crf > 51) problems.push_back("render.crf: expected 0..51");
  if (job.png_compression < 0 || job.png_compression > 9) {
    problems.push_back("render.png_compression: expected 0..9");
  }
  if (job.gl != "osmesa" && job.gl != "egl")
    problems.push_back("render.gl: '" + job.gl + "' (expected osmesa or egl)");
  if (job.sheet_frames < 1) problems.push_back("render.sheet_frames: at least 1");
  if (!job.frames.empty() && job.frames != kExtrapolatingFrames) {
    try {
      FrameSelection s;
      parse_frame_range(job.frames, s);
    } catch (const UsageError& e) {
      problems.push_back(std::string("render.frames: ") + e.what());
    }
  }
  collect_check_problems(job, problems);
  collect_input_problems(job, problems);  // --inputs-under
}

void throw_job_problems(const JobSpec& job, const std::vector<std::string>& problems) {
  throw_problems(job.path.empty() ? "job: " : job.path + ": ", problems);
}

void check_job(const JobSpec& job) {
  std::vector<std::string> problems;
  collect_job_problems(job, problems);
  if (!problems.empty()) throw_job_problems(job, problems);
}

}  // namespace cli
