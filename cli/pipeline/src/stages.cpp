#include "pipeline/stages.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>

#include "base/atomic_file.h"
#include "pipeline/comparison.h"
#include "pipeline/job_paths.h"
#include "pipeline/report.h"
#include "render/audio.h"
#include "render/timeline.h"

namespace pipeline {
namespace fs = std::filesystem;
using nlohmann::json;

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void say(const RunOptions& options, const std::string& line) {
  pipeline::say(options.global, line);
}

// File-system-safe names for the methods' outputs: the method name, made unique by a suffix.
std::vector<std::string> method_slugs(const JobSpec& job) {
  std::vector<std::string> slugs;
  std::map<std::string, int> seen;
  for (const auto& method : job.methods) {
    const int count = ++seen[method.name];
    slugs.push_back(count == 1 ? method.name : method.name + "-" + std::to_string(count));
  }
  return slugs;
}

rig::LoadOptions rig_options(const JobSpec& job) {
  rig::LoadOptions load;
  load.data_root = data_root_or_default(job.data_root);  // as every other command
  load.check_read = read_guard(job.inputs_under);        // nothing outside --inputs-under is read
  return load;
}

ClipReview clip_review_of(const JobSpec& job) {
  ClipReview review;
  for (const auto& [key, value] : review_fields(job.review, review_subject(job))) {
    if (key == "shot") review.shot = value;
    if (key == "version") review.version = value;
  }
  review.source = job.source;
  review.character = job.character;
  for (const JobMethod& m : job.methods) review.methods.emplace_back(m.name, m.caption);
  return review;
}

// What a fit stage leaves for the render stage and for `rigmap encode`.
void write_clip_info(const ClipInfo& clip, const std::string& path) {
  json description = {{"format", "rigmap-clip"},
                      {"version", 1},
                      {"fps", clip.fps},
                      {"frames", clip.frames},
                      {"frames_dir", clip.frames_dir},
                      {"pattern", clip.pattern},
                      {"extrapolation", clip.extrapolation},
                      {"labelled", clip.labelled}};
  if (!clip.timecode.empty()) description["timecode"] = clip.timecode;
  if (!clip.audio.empty()) {
    description["audio"] = clip.audio;
    description["audio_start"] = clip.audio_start;
  }
  json methods = json::array();
  for (const auto& [name, caption] : clip.review.methods)
    methods.push_back({{"name", name}, {"caption", caption}});
  description["review"] = {{"shot", clip.review.shot},
                           {"version", clip.review.version},
                           {"source", clip.review.source},
                           {"character", clip.review.character},
                           {"methods", methods}};
  rigmap::AtomicFile file(path);
  file.stream() << description.dump() << '\n';
  file.commit();
}

void set_clip_sound(const JobSpec& job, const retarget::Sequence& src, ClipInfo& clip) {
  if (clip.frames.empty() || job.frames == kExtrapolatingFrames) return;
  const render::ClipTimeline take = render::timeline_of(src);
  const int first = src.row_of_frame(clip.frames.front());
  clip.timecode = render::row_timecode(take, first, clip.fps);
  render::AudioPlacement placement;
  placement.what = "source.audio";
  if (!job.audio.empty()) {
    placement.path = resolve(job, job.audio);
  } else if (!job.source_video.empty() &&
             render::audio_problem(resolve(job, job.source_video)).empty()) {
    placement.path = resolve(job, job.source_video);
    placement.what = "source.video (its audio)";
  }
  if (placement.path.empty()) return;
  placement.has_offset = job.has_audio_offset;
  placement.offset = job.audio_offset;
  clip.audio_start = render::align_audio(placement, take, first,
                                         static_cast<double>(clip.frames.size()) / clip.fps);
  clip.audio = fs::absolute(placement.path).string();
}

ClipInfo read_clip_info(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    throw UsageError(path + ": missing (run the fit stage first: rigmap run JOB.json --stage fit)");
  }
  try {
    const json description = json::parse(in);
    ClipInfo clip;
    clip.fps = description.at("fps").get<double>();
    clip.frames = description.at("frames").get<std::vector<int64_t>>();
    clip.frames_dir = description.at("frames_dir").get<std::string>();
    clip.pattern = description.at("pattern").get<std::string>();
    clip.extrapolation = description.value("extrapolation", std::vector<double>{});
    clip.labelled = description.value("labelled", std::vector<int64_t>{});
    clip.timecode = description.value("timecode", std::string());
    clip.audio = description.value("audio", std::string());
    clip.audio_start = description.value("audio_start", 0.0);
    if (description.contains("review")) {
      const json& review = description["review"];
      clip.review.shot = review.value("shot", std::string());
      clip.review.version = review.value("version", std::string());
      clip.review.source = review.value("source", std::string());
      clip.review.character = review.value("character", std::string());
      for (const json& m : review.value("methods", json::array()))
        clip.review.methods.emplace_back(m.at("name").get<std::string>(),
                                         m.at("caption").get<std::string>());
    }
    return clip;
  } catch (const json::exception& e) {
    throw UsageError(path + ": not a rigmap clip description: " + e.what());
  }
}

// The frames the job's clip covers (render.frames; all when empty).
FrameSelection job_selection(const JobSpec& job) {
  FrameSelection selection;
  if (!job.frames.empty() && job.frames != kExtrapolatingFrames)
    parse_frame_range(job.frames, selection);
  return selection;
}

std::vector<int> job_rows(const JobSpec& job, const std::vector<int64_t>& frames,
                          const std::vector<double>& flag, const FrameSelection& selection) {
  std::vector<int> rows = select_rows(frames, selection);
  if (job.frames != kExtrapolatingFrames) return rows;
  std::vector<int> guessing;
  for (int r : rows) {
    if (static_cast<size_t>(r) < flag.size() && flag[static_cast<size_t>(r)] > 1.0)
      guessing.push_back(r);
  }
  return guessing;
}

}  // namespace pipeline
