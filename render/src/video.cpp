// H.264 / ProRes writing into MP4 or QuickTime (with an AAC or PCM track and a start timecode)
// and video decoding with FFmpeg's libraries.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "audio_track.h"
#include "base/atomic_file.h"
#include "media.h"
#include "render/frame_sink.h"
#include "rig/error.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/imgutils.h>
#include <libavutil/log.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

namespace render {

std::string av_error(int code) {
  char buf[AV_ERROR_MAX_STRING_SIZE] = {0};
  av_strerror(code, buf, sizeof buf);
  return buf;
}

int open_media_stream(const std::string& path, int type, const std::string& missing,
                      AVFormatContext** format, AVCodecContext** codec) {
  int rc = avformat_open_input(format, path.c_str(), nullptr, nullptr);
  if (rc < 0) throw rig::InputError(path, "", "cannot open: " + av_error(rc));
  rc = avformat_find_stream_info(*format, nullptr);
  if (rc < 0) throw rig::InputError(path, "", "cannot read stream info: " + av_error(rc));
  const AVCodec* decoder = nullptr;
  const int stream =
      av_find_best_stream(*format, static_cast<AVMediaType>(type), -1, -1, &decoder, 0);
  if (stream < 0 || !decoder) throw rig::InputError(path, "", missing);
  if (!codec) return stream;
  *codec = avcodec_alloc_context3(decoder);
  if (!*codec) throw std::runtime_error("'" + path + "': avcodec_alloc_context3 failed");
  avcodec_parameters_to_context(*codec, (*format)->streams[stream]->codecpar);
  rc = avcodec_open2(*codec, decoder, nullptr);
  if (rc < 0) throw rig::InputError(path, "", "cannot open the decoder: " + av_error(rc));
  return stream;
}

namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what, int code = 0) {
  throw std::runtime_error("video '" + path + "': " + what +
                           (code ? " (" + av_error(code) + ")" : std::string()));
}

// libx264's presets; any other name makes avcodec_open2 fail with "Invalid argument".
void check_preset(const VideoOptions& options) {
  const std::string problem = x264_preset_problem(options.preset);
  if (!problem.empty()) throw rigmap::InputError(options.path, "preset", problem);
}

bool is_mov_path(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".mov";
}

void check_codec(const VideoOptions& options) {
  const std::string problem = video_codec_problem(options.codec, options.path);
  if (!problem.empty()) throw rigmap::InputError(options.path, "codec", problem);
}

class VideoSink : public FrameSink {
 public:
  VideoSink(int width, int height, const VideoOptions& options)
      : options_(options),
        file_(options.path, rigmap::AtomicFile::Writer::kExternal),
        tmp_(file_.temporary_path()),
        width_(width),
        height_(height) {
    if (width < 1 || height < 1) fail(options.path, "frame size must be positive");
    if (options.fps.num < 1 || options.fps.den < 1) fail(options.path, "frame rate must be > 0");
    check_codec(options);
    prores_ = options.codec == "prores";
    if (!prores_) check_preset(options);
    mov_ = is_mov_path(options.path);
    pix_fmt_ = prores_ ? AV_PIX_FMT_YUV422P10LE : AV_PIX_FMT_YUV420P;
    enc_width_ = width + (width & 1);
    enc_height_ = height + (height & 1);
    try {
      open();
    } catch (...) {
      close();
      throw;
    }
  }

  ~VideoSink() override {
    close();  // file_ removes the temporary unless finish() committed it
  }

  void write(const Image& image, int64_t /*frame*/) override {
    if (finished_) throw std::logic_error("video: write after finish");
    if (image.width != width_ || image.height != height_) {
      fail(options_.path, "frame of " + std::to_string(image.width) + "x" +
                              std::to_string(image.height) + " in a video of " +
                              std::to_string(width_) + "x" + std::to_string(height_));
    }
    int rc = av_frame_make_writable(frame_);
    if (rc < 0) fail(options_.path, "av_frame_make_writable failed", rc);
    // swscale reads its RGBA input in blocks, past the end of a row a few pixels wide (2 to 6),
    // so it reads from rows padded to 64 pixels (and one spare row), never from the Image.
    // Odd sizes are made even by repeating the last column and row.
    for (int y = 0; y < enc_height_; ++y) {
      const uint8_t* row = image.pixel(0, std::min(y, height_ - 1));
      uint8_t* dst = padded_.data() + static_cast<size_t>(y) * padded_stride_;
      std::copy(row, row + width_ * 4, dst);
      if (enc_width_ != width_)
        std::copy(row + (width_ - 1) * 4, row + width_ * 4, dst + width_ * 4);
    }
    const uint8_t* planes[1] = {padded_.data()};
    const int strides[1] = {padded_stride_};
    sws_scale(sws_, planes, strides, 0, enc_height_, frame_->data, frame_->linesize);
    frame_->pts = next_pts_++;
    rc = avcodec_send_frame(codec_, frame_);
    if (rc < 0) fail(options_.path, "avcodec_send_frame failed", rc);
    drain(false);
    if (audio_) audio_->write_until(seconds_at(next_pts_));
  }

  void finish() override {
    if (finished_) return;
    int rc = avcodec_send_frame(codec_, nullptr);
    if (rc < 0) fail(options_.path, "flushing the encoder failed", rc);
    drain(true);
    if (audio_) audio_->finish(seconds_at(next_pts_));
    rc = av_write_trailer(format_);
    if (rc < 0) fail(options_.path, "av_write_trailer failed", rc);
    close();
    file_.commit();
    finished_ = true;
  }

 private:
  void open() {
    // libx264 and the muxer log statistics to stderr at the default level: a farm log wants our
    // progress lines, not theirs. Errors still come through (and every failed call throws).
    if (av_log_get_level() > AV_LOG_ERROR) av_log_set_level(AV_LOG_ERROR);
    const char* encoder = prores_ ? "prores_ks" : "libx264";
    const AVCodec* codec = avcodec_find_encoder_by_name(encoder);
    if (!codec) {
      fail(options_.path, std::string("FFmpeg has no ") + encoder +
                              " encoder (apt-get install libavcodec59 libx264-164)");
    }
    const char* container = mov_ ? "mov" : "mp4";
    int rc = avformat_alloc_output_context2(&format_, nullptr, container, tmp_.c_str());
    if (rc < 0 || !format_) {
      fail(options_.path, std::string("avformat_alloc_output_context2(") + container + ") failed",
           rc);
    }
    stream_ = avformat_new_stream(format_, nullptr);
    if (!stream_) fail(options_.path, "avformat_new_stream failed");
    codec_ = avcodec_alloc_context3(codec);
    if (!codec_) fail(options_.path, "avcodec_alloc_context3 failed");
    codec_->width = enc_width_;
    codec_->height = enc_height_;
    codec_->pix_fmt = pix_fmt_;
    codec_->time_base = AVRational{options_.fps.den, options_.fps.num};
    codec_->framerate = AVRational{options_.fps.num, options_.fps.den};
    // A fixed GOP of one second: keyframes at the same frames in every clip of a rate.
    const int gop = std::max(1, static_cast<int>(std::lround(options_.fps.value())));
    codec_->gop_size = prores_ ? 1 : gop;
    codec_->keyint_min = prores_ ? 1 : gop;
    codec_->color_range = AVCOL_RANGE_MPEG;
    codec_->colorspace = AVCOL_SPC_BT709;
    codec_->color_primaries = AVCOL_PRI_BT709;
    codec_->color_trc = AVCOL_TRC_BT709;
    codec_->thread_count = options_.threads;
    if (format_->oformat->flags & AVFMT_GLOBALHEADER) codec_->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    AVDictionary* opts = nullptr;
    if (prores_) {
      av_dict_set(&opts, "profile", "hq", 0);  // 422 HQ (apch)
      av_dict_set(&opts, "vendor", "apl0", 0);
    } else {
      av_dict_set(&opts, "preset", options_.preset.c_str(), 0);
      av_dict_set(&opts, "crf", std::to_string(options_.crf).c_str(), 0);
      av_dict_set(&opts, "x264-params", "scenecut=0", 0);  // no keyframes off the GOP grid
    }
    rc = avcodec_open2(codec_, codec, &opts);
    av_dict_free(&opts);
    if (rc < 0) {
      fail(options_.path,
           prores_ ? std::string("avcodec_open2(prores_ks, profile hq) failed")
                   : "avcodec_open2(libx264, preset " + options_.preset + ", crf " +
                         std::to_string(options_.crf) + ") failed",
           rc);
    }
    rc = avcodec_parameters_from_context(stream_->codecpar, codec_);
    if (rc < 0) fail(options_.path, "avcodec_parameters_from_context failed", rc);
    stream_->time_base = codec_->time_base;
    stream_->avg_frame_rate = codec_->framerate;
    stream_->r_frame_rate = codec_->framerate;
    // The start timecode: the mp4 and mov muxers write a tmcd track for a video stream that has
    // one.
    if (!options_.timecode.empty())
      av_dict_set(&stream_->metadata, "timecode", options_.timecode.c_str(), 0);
    if (!options_.audio.empty())
      audio_ = std::make_unique<AudioTrack>(format_, options_.path, options_.audio,
                                            options_.audio_start, mov_);
    rc = avio_open(&format_->pb, tmp_.c_str(), AVIO_FLAG_WRITE);
    if (rc < 0) fail(options_.path, "cannot open " + tmp_ + " for writing", rc);
    // The index (moov) before the media, so that players start before the download ends.
    AVDictionary* mux = nullptr;
    av_dict_set(&mux, "movflags", "+faststart", 0);
    rc = avformat_write_header(format_, &mux);
    av_dict_free(&mux);
    if (rc < 0) fail(options_.path, "avformat_write_header failed", rc);

    frame_ = av_frame_alloc();
    packet_ = av_packet_alloc();
    if (!frame_ || !packet_) fail(options_.path, "out of memory allocating frames");
    frame_->format = pix_fmt_;
    // ProRes writes the frame's colour tags into every frame header (the mov's colr follows).
    frame_->color_range = codec_->color_range;
    frame_->colorspace = codec_->colorspace;
    frame_->color_primaries = codec_->color_primaries;
    frame_->color_trc = codec_->color_trc;
    frame_->width = enc_width_;
    frame_->height = enc_height_;
    rc = av_frame_get_buffer(frame_, 0);
    if (rc < 0) fail(options_.path, "av_frame_get_buffer failed", rc);
    sws_ = sws_getContext(enc_width_, enc_height_, AV_PIX_FMT_RGBA, enc_width_, enc_height_,
                          pix_fmt_, SWS_BICUBIC, nullptr, nullptr, nullptr);
    if (!sws_) fail(options_.path, "sws_getContext(RGBA -> YUV) failed");
    const int* bt709 = sws_getCoefficients(SWS_CS_ITU709);
    sws_setColorspaceDetails(sws_, bt709, 1, bt709, 0, 0, 1 << 16, 1 << 16);
    padded_stride_ = FFALIGN(enc_width_, 64) * 4;
    padded_.assign(static_cast<size_t>(padded_stride_) * (enc_height_ + 1), 0);
  }

  void drain(bool flushing) {
    for (;;) {
      int rc = avcodec_receive_packet(codec_, packet_);
      if (rc == AVERROR(EAGAIN) || rc == AVERROR_EOF) return;
      if (rc < 0) fail(options_.path, "avcodec_receive_packet failed", rc);
      packet_->duration = 1;
      av_packet_rescale_ts(packet_, codec_->time_base, stream_->time_base);
      packet_->stream_index = stream_->index;
      rc = av_interleaved_write_frame(format_, packet_);
      if (rc < 0) fail(options_.path, "av_interleaved_write_frame failed", rc);
    }
    (void)flushing;
  }

  double seconds_at(int64_t frames) const {
    return static_cast<double>(frames) * options_.fps.den / options_.fps.num;
  }

  void close() {
    audio_.reset();
    if (sws_) sws_freeContext(sws_);
    sws_ = nullptr;
    if (frame_) av_frame_free(&frame_);
    if (packet_) av_packet_free(&packet_);
    if (codec_) avcodec_free_context(&codec_);
    if (format_) {
      if (format_->pb) avio_closep(&format_->pb);
      avformat_free_context(format_);
      format_ = nullptr;
    }
  }

  VideoOptions options_;
  rigmap::AtomicFile file_;
  std::string tmp_;
  int width_, height_, enc_width_ = 0, enc_height_ = 0;
  AVFormatContext* format_ = nullptr;
  AVStream* stream_ = nullptr;
  AVCodecContext* codec_ = nullptr;
  AVFrame* frame_ = nullptr;
  AVPacket* packet_ = nullptr;
  SwsContext* sws_ = nullptr;
  std::unique_ptr<AudioTrack> audio_;
  std::vector<uint8_t> padded_;  // the frame's rows, padded_stride_ bytes apart (see write)
  int padded_stride_ = 0;
  int64_t next_pts_ = 0;
  AVPixelFormat pix_fmt_ = AV_PIX_FMT_YUV420P;
  bool prores_ = false, mov_ = false;
  bool finished_ = false;
};

}  // namespace

std::unique_ptr<FrameSink> make_video_sink(int width, int height, const VideoOptions& options) {
  return std::make_unique<VideoSink>(width, height, options);
}

struct VideoReader::Impl {
  std::string path;
  AVFormatContext* format = nullptr;
  AVCodecContext* codec = nullptr;
  AVFrame* frame = nullptr;
  AVPacket* packet = nullptr;
  SwsContext* sws = nullptr;
  // What swscale converts into (see convert), copied row by row into the caller's Image.
  AVFrame* rgba = nullptr;
  int rgba_width = 0;  // the frames' width that `rgba` was allocated for
  int stream = -1;
  int64_t next_index = 0;  // index of the frame the next read() returns
  bool eof = false;

  void open() {
    stream = open_media_stream(path, AVMEDIA_TYPE_VIDEO,
                               "no decodable video stream (found none FFmpeg can decode)", &format,
                               &codec);
    frame = av_frame_alloc();
    packet = av_packet_alloc();
    next_index = 0;
    eof = false;
  }

  void close() {
    if (sws) sws_freeContext(sws);
    sws = nullptr;
    if (rgba) av_frame_free(&rgba);
    if (frame) av_frame_free(&frame);
    if (packet) av_packet_free(&packet);
    if (codec) avcodec_free_context(&codec);
    if (format) avformat_close_input(&format);
  }

  // Decodes the next frame into `frame`; false at the end.
  bool decode_next() {
    for (;;) {
      int rc = avcodec_receive_frame(codec, frame);
      if (rc == 0) return true;
      if (rc == AVERROR_EOF) return false;
      if (rc != AVERROR(EAGAIN))
        throw rig::InputError(path, "", "decoding failed: " + av_error(rc));
      if (eof) return false;
      rc = av_read_frame(format, packet);
      if (rc < 0) {
        eof = true;
        avcodec_send_packet(codec, nullptr);
        continue;
      }
      if (packet->stream_index == stream) {
        rc = avcodec_send_packet(codec, packet);
        if (rc < 0 && rc != AVERROR(EAGAIN)) {
          av_packet_unref(packet);
          throw rig::InputError(path, "frame " + std::to_string(next_index),
                                "decoding failed: " + av_error(rc));
        }
      }
      av_packet_unref(packet);
    }
  }

  // The decoded frame as RGBA in `out`. swscale's SIMD converters (yuv420p -> RGBA among them)
  // work in blocks of 8 or more pixels: into rows of exactly width x 4 bytes they write whole
  // blocks past the end of each row (past the end of the buffer after the last row) or, where
  // they round the block count down to stay inside the stride, leave the last columns
  // unconverted. So they convert into an FFmpeg frame whose rows have room for a whole block
  // more (av_frame_get_buffer aligns and pads them; the width asked for is rounded up to 64
  // pixels besides), and the rows are copied out.
  void convert(Image& out) {
    const int w = frame->width, h = frame->height;
    sws = sws_getCachedContext(sws, w, h, static_cast<AVPixelFormat>(frame->format), w, h,
                               AV_PIX_FMT_RGBA, SWS_BICUBIC, nullptr, nullptr, nullptr);
    if (!sws) throw std::runtime_error("video '" + path + "': sws_getCachedContext failed");
    if (!rgba || rgba_width != w || rgba->height != h) {
      if (rgba) av_frame_free(&rgba);
      rgba = av_frame_alloc();
      if (!rgba) throw std::runtime_error("video '" + path + "': av_frame_alloc failed");
      rgba->format = AV_PIX_FMT_RGBA;
      rgba->width = FFALIGN(w, 64);
      rgba->height = h;
      const int rc = av_frame_get_buffer(rgba, 0);
      if (rc < 0) {
        av_frame_free(&rgba);
        throw std::runtime_error("video '" + path + "': av_frame_get_buffer failed (" +
                                 av_error(rc) + ")");
      }
      rgba_width = w;
    }
    sws_scale(sws, frame->data, frame->linesize, 0, h, rgba->data, rgba->linesize);
    out.resize(w, h);
    const size_t row = static_cast<size_t>(w) * 4;
    for (int y = 0; y < h; ++y) {
      const uint8_t* from = rgba->data[0] + static_cast<size_t>(y) * rgba->linesize[0];
      std::copy(from, from + row, out.pixel(0, y));
    }
  }
};

VideoReader::VideoReader(const std::string& path) : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  try {
    impl_->open();
  } catch (...) {
    impl_->close();
    throw;
  }
}

VideoReader::~VideoReader() { impl_->close(); }

int VideoReader::width() const { return impl_->codec->width; }
int VideoReader::height() const { return impl_->codec->height; }
Rational VideoReader::fps() const {
  const AVRational r = impl_->format->streams[impl_->stream]->avg_frame_rate;
  if (r.num > 0 && r.den > 0) return {r.num, r.den};
  return {30, 1};
}
int64_t VideoReader::frame_count() const {
  return impl_->format->streams[impl_->stream]->nb_frames;
}

bool VideoReader::read(Image& out) {
  if (!impl_->decode_next()) return false;
  impl_->convert(out);
  ++impl_->next_index;
  return true;
}

bool VideoReader::read_frame(int64_t index, Image& out) {
  if (index < 0) return false;
  if (index < impl_->next_index) {
    impl_->close();
    impl_->open();
  }
  while (impl_->next_index < index) {
    if (!impl_->decode_next()) return false;
    ++impl_->next_index;
  }
  return read(out);
}

std::string video_codec_problem(const std::string& codec, const std::string& path) {
  if (codec != "h264" && codec != "prores")
    return "unknown video codec '" + codec + "', expected h264 or prores";
  if (codec == "prores" && !path.empty() && !is_mov_path(path))
    return "ProRes is written into QuickTime only: expected a .mov path, got '" + path + "'";
  return {};
}

std::string x264_preset_problem(const std::string& preset) {
  static const char* const kPresets[] = {"ultrafast", "superfast", "veryfast", "faster",
                                         "fast",      "medium",    "slow",     "slower",
                                         "veryslow",  "placebo"};
  for (const char* known : kPresets)
    if (preset == known) return {};
  return "unknown x264 preset '" + preset +
         "', expected ultrafast, superfast, veryfast, faster, fast, medium, slow, slower, "
         "veryslow or placebo";
}

}  // namespace render
