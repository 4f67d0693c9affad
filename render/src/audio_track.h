#pragma once
// The audio track of a video being written (video.cpp): decodes an audio file with FFmpeg,
// resamples it (libswresample) to the encoder's format and encodes it with FFmpeg's native `aac`
// encoder (MP4) or as PCM (QuickTime: pcm_s16le for 8/16-bit sources, else pcm_s24le), in step with
// the video, holding a packet or two of samples, never the file.

#include <cstdint>
#include <memory>
#include <string>

struct AVFormatContext;

namespace render {

class AudioTrack {
 public:
  // Adds an audio stream to `out` (call before avformat_write_header). `start` is the time in
  // the file (seconds; negative: silence first) that plays at time 0 of the video. Throws
  // rigmap::InputError naming `audio_path` when it cannot be read or has no audio stream.
  AudioTrack(AVFormatContext* out, const std::string& video_path, const std::string& audio_path,
             double start, bool pcm = false);
  ~AudioTrack();
  AudioTrack(const AudioTrack&) = delete;
  AudioTrack& operator=(const AudioTrack&) = delete;

  // Encodes the audio up to `seconds` of the video (whole encoder frames only) and writes its
  // packets into `out` (av_interleaved_write_frame).
  void write_until(double seconds);
  // Encodes up to exactly `seconds` (silence past the file's end), flushes the encoder.
  void finish(double seconds);

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace render
