#pragma once
// Where composed frames go: an image sequence (OpenImageIO), an H.264 MP4 (FFmpeg's libraries
// with libx264; an AAC track and a start timecode on request), or any sink run on its own thread so
// that writing overlaps rendering.
//
// Frames stream through: a sink holds at most a few frames, never the clip. Every file is
// written under a temporary name and renamed when complete; a sink destroyed without finish()
// removes what it had not completed.

#include <cstdint>
#include <memory>
#include <string>

#include "render/image.h"
#include "render/image_io.h"

namespace render {

class FrameSink {
 public:
  virtual ~FrameSink() = default;
  // Takes one frame; `frame` is its real frame number (used in file names). Frames of one sink
  // all have the same size. Throws std::runtime_error when writing fails.
  virtual void write(const Image& image, int64_t frame) = 0;
  // Completes the output (flushes the encoder, renames the file). Further writes are errors.
  virtual void finish() = 0;
};

// A frame rate as a fraction (30000/1001 for 29.97).
struct Rational {
  int num = 30;
  int den = 1;
  double value() const { return static_cast<double>(num) / den; }
};
// The fraction for `fps`: NTSC rates (23.976, 29.97, 59.94, ...) become N*1000/1001, others the
// nearest fraction with a denominator up to 1001. Throws std::invalid_argument for fps <= 0.
Rational fps_to_rational(double fps);

struct ImageSequenceOptions {
  std::string directory;                   // created when missing
  std::string pattern = "frame_%05d.png";  // one integer conversion; extension picks the format
  ImageWriteOptions write;
};
// Writes DIR/frame_00012.png for frame 12. Throws std::invalid_argument for a bad pattern.
std::unique_ptr<FrameSink> make_image_sequence_sink(const ImageSequenceOptions& options);
// The file name of `frame` under `pattern` (frame_%05d.png, 12 -> frame_00012.png).
std::string format_frame_name(const std::string& pattern, int64_t frame);

// The video codecs VideoOptions::codec names: "h264" (libx264, yuv420p; .mp4 or .mov) and
// "prores" (prores_ks, 422 HQ, 10-bit yuv422p10le; .mov only). Empty when `codec` is one of them
// (for `path`, when given: ProRes needs .mov), else the message that refuses it.
std::string video_codec_problem(const std::string& codec, const std::string& path = "");

struct VideoOptions {
  // The container follows the extension: .mov writes QuickTime (PCM audio, which review tools
  // built without an AAC decoder such as OpenRV play), anything else MP4 (AAC audio). Both get
  // BT.709 tags, a tmcd track for `timecode` and the index first (+faststart).
  std::string path;
  std::string codec = "h264";  // "h264" or "prores" (video_codec_problem)
  Rational fps;                // constant frame rate of the output
  // H.264: a keyframe every second of frames (GOP = keyint_min = round(fps), no scene-cut
  // keyframes), so that review tools seek to the same frames in every clip; B-frames as the
  // preset chooses. ProRes is intra-only: every frame is a keyframe. crf/preset are x264's.
  int crf = 18;                     // x264 constant rate factor (0 lossless .. 51)
  std::string preset = "veryfast";  // x264 preset (ultrafast .. veryslow)
  // Encoder threads. A fixed count, not the machine's: x264 writes its thread count into the
  // stream and frame threads shape its decisions, so a clip's bytes then stay the same on any
  // machine (tested). 0 = FFmpeg's choice (x264: 1.5 x the CPUs it may use).
  int threads = 4;
  // Sound: an audio file (a WAV, or any file FFmpeg reads with an audio stream), encoded as AAC
  // in an MP4 (FFmpeg's native encoder; its rate when AAC has it, else 48 kHz; mono or stereo),
  // as PCM in a .mov (pcm_s16le for 8/16-bit sources, else pcm_s24le; the file's rate) from time
  // `audio_start` of the file (seconds; negative: that much silence first) at the first frame,
  // padded with silence past its end and cut at the last frame's end. Empty: no audio track.
  std::string audio;
  double audio_start = 0.0;
  // The first frame's timecode "HH:MM:SS:FF" at `fps`, written as the file's tmcd track (the
  // video stream's "timecode", which ffprobe shows). Empty: none.
  std::string timecode;
};
// Empty when `preset` is one of libx264's presets, else the message that refuses it ("unknown x264
// preset 'x', expected ultrafast, ..."): jobs check their preset before any work with it.
std::string x264_preset_problem(const std::string& preset);
// An H.264 (libx264) yuv420p MP4 or .mov (or a ProRes .mov) of width x height frames at a constant
// rate: frame i (in write order) has pts i and lasts one frame. Odd sizes are padded to even by
// repeating the last column / row. Throws std::runtime_error naming the FFmpeg call that failed,
// rigmap::InputError naming the audio file when it cannot be read or has no audio stream
// (render/audio.h checks it).
std::unique_ptr<FrameSink> make_video_sink(int width, int height, const VideoOptions& options);

// Runs `sink` on a worker thread: write() copies the frame into a queue of at most
// `queue_depth` frames (blocking when full) and returns; errors of the worker are rethrown by
// the next write() or by finish().
std::unique_ptr<FrameSink> make_threaded_sink(std::unique_ptr<FrameSink> sink, int queue_depth = 3);

// Decodes a video file (anything FFmpeg reads: .mov, .mp4) frame by frame into RGBA images.
class VideoReader {
 public:
  // Throws rig::InputError naming the file when it cannot be opened or has no video stream.
  explicit VideoReader(const std::string& path);
  ~VideoReader();
  VideoReader(const VideoReader&) = delete;
  VideoReader& operator=(const VideoReader&) = delete;

  int width() const;
  int height() const;
  Rational fps() const;         // the stream's average frame rate
  int64_t frame_count() const;  // from the container, 0 when unknown

  // The next frame into `out`; false at the end of the stream.
  bool read(Image& out);
  // Frame `index` (0-based, decode order) into `out`, decoding forward from the current
  // position; an index before the current one reopens the file. False past the end.
  bool read_frame(int64_t index, Image& out);

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace render
