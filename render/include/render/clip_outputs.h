#pragma once
// The files a clip's run writes: its frames (an image sequence) and its video, and the video
// encoded afterwards from frames rendered in shards.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "render/clip.h"
#include "render/frame_sink.h"
#include "render/image_io.h"

namespace render {

// The files of a clip: a frame sequence (PNG, EXR or JPEG by the pattern's extension) and an
// H.264 MP4, each written on its own thread.
struct ClipOutputOptions {
  std::string frames_directory;  // empty: no frames (created when missing)
  std::string frame_pattern = "frame_%05d.png";
  ImageWriteOptions write;
  std::string video;  // empty: no video (its folder is created when missing)
  double video_fps = 30.0;
  std::string codec = "h264";  // VideoOptions::codec: h264 or prores (.mov)
  int crf = 18;
  std::string preset = "veryfast";
  // The video's sound and start timecode (VideoOptions; render/audio.h places the audio).
  std::string audio;
  double audio_start = 0.0;
  std::string timecode;
  // Frames the video holds before the run's first row (ClipRun::lead_in, a slate): `audio_start`
  // and `timecode` are those of the first row, so the sound and the timecode track start that
  // many frames earlier and the first row keeps its sound and its timecode.
  int lead_in_frames = 0;
};
struct ClipOutputs {
  std::unique_ptr<FrameSink> frames, video;
  // The frames take what this run renders (frames kept from an earlier run are on disk already),
  // the video every frame of the run.
  void attach(ClipRun& run) const;
};
ClipOutputs make_clip_outputs(const ClipOutputOptions& options, int width, int height);

// Joins the numbered images `frames` of DIRECTORY/PATTERN (a clip rendered in shards) into a
// video of the first image's size, streaming one image at a time. Throws rigmap::InputError
// naming the folder and listing the missing frames (as runs, 12-40) when any is missing, or when
// `frames` is empty.
void encode_image_sequence(const std::string& directory, const std::string& pattern,
                           const std::vector<int64_t>& frames, const VideoOptions& video,
                           const std::function<void(int64_t done, int64_t total)>& progress = {});

}  // namespace render
