#pragma once
// The sound and timecode of a review clip: where the performance's audio (a WAV, or the audio
// track of any file FFmpeg reads, such as a Live Link Face .mov) falls against the clip's frames,
// and the timecode of the clip's first frame. The MP4 writer (render/frame_sink.h, VideoOptions)
// encodes the audio as AAC and writes the timecode as a tmcd track.
//
// The alignment rule (render::align_audio), on the take's clock: a frame's time is its timecode
// when the take has timecodes (Live Link Face: seconds since midnight), else frame / fps.
//   1. An explicit offset: the audio starts `offset` seconds after the take's first frame
//      (negative: before it).
//   2. Else, when the take has timecodes and the audio file a start timecode (FFmpeg's
//      "timecode" of the file or of a stream, e.g. a .mov's tmcd track; or a WAV's bext
//      time_reference), the audio starts at that time of day.
//   3. Else the audio starts with the take's first frame.
// The video's first frame plays the audio from the first rendered frame's time on; the audio is
// padded with silence where it starts late or ends early and cut at the video's last frame.

#include <string>

#include "render/timeline.h"

namespace render {

// Empty when `path` opens with FFmpeg and holds an audio stream it can decode, else what is
// wrong ("does not exist", "has no audio stream ...").
std::string audio_problem(const std::string& path);

// The start timecode a media file carries, in seconds since midnight (HH:MM:SS:FF read at
// `fps` frames a second, rounded: nominal, as Live Link Face's timecodes): FFmpeg's "timecode"
// of the file or one of its streams, else a WAV's bext time_reference (samples since midnight).
// False when it has none or cannot be read.
bool media_start_timecode(const std::string& path, double fps, double& seconds);

struct AudioPlacement {
  std::string path;            // the audio; empty: none
  bool has_offset = false;     // rule 1 (an explicit offset) rather than rules 2-3
  double offset = 0.0;         // seconds from the take's first frame to the audio's start
  std::string what = "audio";  // names the option in errors (--audio, source.audio)
};

// The time in `placement.path` (seconds from its first sample; negative: that much silence
// first) that plays with timeline row `first_row`, the first frame of a video of `clip_seconds`.
// Throws rigmap::InputError naming the file when it is missing, has no audio stream, or, placed
// so, holds no sound during the clip (it ends before the first frame or starts after the last).
double align_audio(const AudioPlacement& placement, const ClipTimeline& take, int first_row,
                   double clip_seconds);

}  // namespace render
