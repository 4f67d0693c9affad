// The checks of a job that read_job() and check_job() run (job.h): every problem, structural or
// not, collected so that a job that cannot run is refused before any work, listing them all.
#include <filesystem>
#include <string>
#include <vector>

#include "pipeline/diff.h"
#include "pipeline/frame_selection.h"
#include "pipeline/global.h"
#include "pipeline/job.h"
#include "pipeline/job_paths.h"
#include "render/audio.h"
#include "render/camera.h"
#include "render/frame_sink.h"
#include "render/look.h"
#include "retarget/adjustments.h"
#include "retarget/method.h"
#include "sequence/error.h"

namespace pipeline {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// A job's option value as retarget's option parser takes it.
retarget::MethodOptionValue option_value(const json& v) {
  if (v.is_number_integer()) {
    return v.is_number_unsigned() && v.get<unsigned long long>() > 1ull << 62
               ? retarget::MethodOptionValue::number(v.get<double>())
               : retarget::MethodOptionValue::integer(v.get<long long>());
  }
  if (v.is_number()) return retarget::MethodOptionValue::number(v.get<double>());
  if (v.is_string()) return retarget::MethodOptionValue::word(v.get<std::string>());
  return retarget::MethodOptionValue::other(v.dump());
}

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
  try {
    render::parse_view_preset(job.view);
  } catch (const rigmap::InputError& e) {
    problems.push_back(std::string("render.view: ") + e.what());
  }
  try {
    render::parse_look_style(job.look);
  } catch (const rigmap::InputError& e) {
    problems.push_back(std::string("render.look: ") + e.what());
  }
  if (!(job.error_max_mm >= 0.0))
    problems.push_back("render.error_max_mm: expected >= 0 (0: automatic)");
  if (!job.data_root.empty()) must_exist("data_root", job.data_root);
  if (!job.video.empty()) {
    const std::string preset = render::x264_preset_problem(job.preset);
    if (!preset.empty()) problems.push_back("render.preset: " + preset);
  }
  {
    const std::string codec = render::video_codec_problem(job.codec, job.video);
    if (!codec.empty()) problems.push_back("render.codec: " + codec);
  }
  if (job.methods.empty()) problems.push_back("methods: at least one method");
  for (size_t i = 0; i < job.methods.size(); ++i) {
    const JobMethod& m = job.methods[i];
    method_settings(m, i, problems);
    const std::string where = "methods[" + std::to_string(i) + "].";
    if (m.name == "mapping" && m.mapping.empty()) {
      problems.push_back(where + "mapping: missing (method mapping's map: a text or csv file)");
    }
    if (!m.mapping.empty() && m.name != "mapping") {
      problems.push_back(where + "mapping: the map of method mapping (for auto, prior)");
    }
    if (!m.prior.empty() && m.name != "auto") {
      problems.push_back(where + "prior: used by method auto only");
    }
    must_exist((where + "mapping").c_str(), m.mapping);
    must_exist((where + "prior").c_str(), m.prior);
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

retarget::MethodSettings method_settings(const JobMethod& method, size_t index,
                                         std::vector<std::string>& problems) {
  const std::string where = "methods[" + std::to_string(index) + "]";
  retarget::MethodSettings settings;
  try {
    settings = retarget::method_settings(method.name, where + ".name");
  } catch (const retarget::InputError& e) {
    problems.push_back(e.what());
  }
  if (!method.adjust.is_null()) {
    try {
      settings.spec.adjustments =
          retarget::parse_adjustments_json(method.adjust.dump(), "", where + ".adjust", false);
    } catch (const retarget::InputError& e) {
      problems.push_back(e.what());
    }
  }
  if (method.options.is_null()) return settings;
  if (!method.options.is_object()) {
    problems.push_back(where + ".options: expected an object of option: value, found " +
                       method.options.dump());
    return settings;
  }
  for (auto it = method.options.begin(); it != method.options.end(); ++it) {
    try {
      retarget::set_method_option(settings, it.key(), option_value(it.value()),
                                  where + ".options." + it.key());
    } catch (const retarget::InputError& e) {
      problems.push_back(e.what());
    }
  }
  return settings;
}

void throw_job_problems(const JobSpec& job, const std::vector<std::string>& problems) {
  throw_problems(job.path.empty() ? "job: " : job.path + ": ", problems);
}

void check_job(const JobSpec& job) {
  std::vector<std::string> problems;
  collect_job_problems(job, problems);
  if (!problems.empty()) throw_job_problems(job, problems);
}

}  // namespace pipeline
