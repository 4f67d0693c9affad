#include "render/clip_outputs.h"

#include <filesystem>

#include "base/error.h"
#include "render/clip.h"
#include "render/timeline.h"

namespace render {

namespace fs = std::filesystem;

void ClipOutputs::attach(ClipRun& run) const {
  if (frames) run.new_frames = frames.get();
  if (video) run.sinks.push_back(video.get());
}

ClipOutputs make_clip_outputs(const ClipOutputOptions& options, int width, int height) {
  ClipOutputs outputs;
  if (!options.frames_directory.empty()) {
    fs::create_directories(options.frames_directory);
    ImageSequenceOptions sequence;
    sequence.directory = options.frames_directory;
    sequence.pattern = options.frame_pattern;
    sequence.write = options.write;
    outputs.frames = make_threaded_sink(make_image_sequence_sink(sequence));
  }
  if (!options.video.empty()) {
    const fs::path parent = fs::path(options.video).parent_path();
    if (!parent.empty()) fs::create_directories(parent);
    VideoOptions video;
    video.path = options.video;
    video.fps = fps_to_rational(options.video_fps);
    video.codec = options.codec;
    video.crf = options.crf;
    video.preset = options.preset;
    video.audio = options.audio;
    video.audio_start = options.audio_start - options.lead_in_frames / video.fps.value();
    video.timecode =
        timecode_frames_before(options.timecode, options.lead_in_frames, options.video_fps);
    outputs.video = make_threaded_sink(make_video_sink(width, height, video));
  }
  return outputs;
}

void encode_image_sequence(const std::string& directory, const std::string& pattern,
                           const std::vector<int64_t>& frames, const VideoOptions& video,
                           const std::function<void(int64_t done, int64_t total)>& progress) {
  const auto file_of = [&](int64_t frame) {
    return (fs::path(directory) / format_frame_name(pattern, frame)).string();
  };
  std::vector<int64_t> missing;
  for (int64_t frame : frames) {
    if (!fs::exists(file_of(frame))) missing.push_back(frame);
  }
  if (!missing.empty()) {
    // Runs of consecutive frames read better than thousands of numbers.
    std::string list;
    for (size_t i = 0; i < missing.size();) {
      size_t j = i;
      while (j + 1 < missing.size() && missing[j + 1] == missing[j] + 1) ++j;
      list += (list.empty() ? "" : ", ") + std::to_string(missing[i]) +
              (j > i ? "-" + std::to_string(missing[j]) : "");
      i = j + 1;
    }
    throw rigmap::InputError(directory, "",
                             std::to_string(missing.size()) + " of " +
                                 std::to_string(frames.size()) + " frames are missing: " + list);
  }
  if (frames.empty()) throw rigmap::InputError(directory, "", "the clip has no frames");
  Image image = read_image(file_of(frames[0]));
  auto sink = make_threaded_sink(make_video_sink(image.width, image.height, video));
  const int64_t total = static_cast<int64_t>(frames.size());
  for (size_t i = 0; i < frames.size(); ++i) {
    if (i > 0) image = read_image(file_of(frames[i]));
    sink->write(image, frames[i]);
    if (progress) progress(static_cast<int64_t>(i + 1), total);
  }
  sink->finish();
}

}  // namespace render
