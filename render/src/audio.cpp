// The performance's audio with FFmpeg's libraries: reading a file's audio stream and start
// timecode, placing it against a clip (render/audio.h), and the AAC track of an MP4
// (audio_track.h).
#include "render/audio.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "audio_track.h"
#include "base/error.h"
#include "media.h"
#include "render/timeline.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/audio_fifo.h>
#include <libavutil/channel_layout.h>
#include <libavutil/log.h>
#include <libavutil/samplefmt.h>
#include <libswresample/swresample.h>
}

namespace render {

namespace {

std::string seconds_text(double seconds) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", seconds);
  return buf;
}

// An audio file opened for its stream (and, on request, its decoder).
struct AudioInput {
  std::string path;
  AVFormatContext* format = nullptr;
  AVCodecContext* codec = nullptr;
  int stream = -1;

  explicit AudioInput(const std::string& file, bool decode = false) : path(file) {
    try {
      open(decode);
    } catch (...) {
      close();
      throw;
    }
  }
  ~AudioInput() { close(); }
  AudioInput(const AudioInput&) = delete;
  AudioInput& operator=(const AudioInput&) = delete;

  void open(bool decode) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec))
      throw rigmap::InputError(path, "", "audio file does not exist");
    if (av_log_get_level() > AV_LOG_ERROR) av_log_set_level(AV_LOG_ERROR);
    stream = open_media_stream(path, AVMEDIA_TYPE_AUDIO,
                               "has no audio stream FFmpeg can decode (expected a WAV or a video "
                               "with sound)",
                               &format, decode ? &codec : nullptr);
  }

  void close() {
    if (codec) avcodec_free_context(&codec);
    if (format) avformat_close_input(&format);
  }

  // Seconds of sound, or 0 when the container does not say.
  double duration() const {
    const AVStream* st = format->streams[stream];
    if (st->duration != AV_NOPTS_VALUE && st->duration > 0)
      return st->duration * av_q2d(st->time_base);
    if (format->duration != AV_NOPTS_VALUE && format->duration > 0)
      return static_cast<double>(format->duration) / AV_TIME_BASE;
    return 0.0;
  }

  bool start_timecode(double fps, double& seconds) const {
    const char* text = nullptr;
    if (const AVDictionaryEntry* e = av_dict_get(format->metadata, "timecode", nullptr, 0))
      text = e->value;
    for (unsigned i = 0; !text && i < format->nb_streams; ++i) {
      if (const AVDictionaryEntry* e =
              av_dict_get(format->streams[i]->metadata, "timecode", nullptr, 0))
        text = e->value;
    }
    long long frames = 0;
    if (text && parse_timecode(text, fps, frames)) {
      seconds = static_cast<double>(frames) / timecode_rate(fps);
      return true;
    }
    // A Broadcast WAV's bext chunk: the first sample's time as samples since midnight.
    if (const AVDictionaryEntry* e = av_dict_get(format->metadata, "time_reference", nullptr, 0)) {
      const int rate = format->streams[stream]->codecpar->sample_rate;
      char* end = nullptr;
      const unsigned long long samples = std::strtoull(e->value, &end, 10);
      if (rate > 0 && end != e->value && *end == '\0') {
        seconds = static_cast<double>(samples) / rate;
        return true;
      }
    }
    return false;
  }
};

}  // namespace

std::string audio_problem(const std::string& path) {
  try {
    AudioInput input(path);
    return {};
  } catch (const rigmap::InputError& e) {
    return e.what();
  }
}

bool media_start_timecode(const std::string& path, double fps, double& seconds) {
  try {
    AudioInput input(path);
    return input.start_timecode(fps, seconds);
  } catch (const rigmap::InputError&) {
    return false;
  }
}

double align_audio(const AudioPlacement& placement, const ClipTimeline& take, int first_row,
                   double clip_seconds) {
  const AudioInput input(placement.path);
  const double take_start = row_seconds(take, 0);
  double audio_start = take_start;  // rule 3
  std::string rule = "starting with the take";
  double timecode = 0.0;
  if (placement.has_offset) {
    audio_start = take_start + placement.offset;
    rule = "offset " + seconds_text(placement.offset) + " s";
  } else if (take.timecodes.size() == take.frames.size() && !take.timecodes.empty() &&
             input.start_timecode(take.fps, timecode)) {
    audio_start = timecode;
    rule = "at its timecode " + format_timecode(timecode, take.fps);
  }
  const double start = row_seconds(take, first_row) - audio_start;
  const double duration = input.duration();
  const std::string frame = std::to_string(take.frames.empty() ? 0 : take.frames[first_row]);
  if (duration > 0.0 && start >= duration) {
    throw rigmap::InputError(placement.path, placement.what,
                             "placed " + rule + ", its " + seconds_text(duration) +
                                 " s of sound end " + seconds_text(start - duration) +
                                 " s before the clip's first frame (" + frame +
                                 "); expected sound during the clip");
  }
  if (start + clip_seconds <= 0.0) {
    throw rigmap::InputError(placement.path, placement.what,
                             "placed " + rule + ", it starts " +
                                 seconds_text(-start - clip_seconds) +
                                 " s after the clip's last frame; expected sound during the clip");
  }
  return start;
}

// ---- the audio track (AAC or PCM) ----

struct AudioTrack::Impl {
  AVFormatContext* out = nullptr;
  std::string video_path;
  AudioInput input;
  AVCodecContext* encoder = nullptr;
  AVStream* stream = nullptr;
  SwrContext* swr = nullptr;
  AVAudioFifo* fifo = nullptr;
  AVFrame* decoded = nullptr;
  AVFrame* frame = nullptr;
  AVPacket* in_packet = nullptr;
  AVPacket* out_packet = nullptr;
  std::vector<std::vector<uint8_t>> converted;  // one buffer per plane
  AVSampleFormat format = AV_SAMPLE_FMT_FLTP;   // the encoder's
  int rate = 48000, channels = 2, frame_size = 1024;
  int planes = 2, sample_bytes = 4;  // planes of `format`; bytes of one sample of one channel
  int64_t skip = 0;                  // samples of the file before the video's time 0
  int64_t silence = 0;               // samples of silence before the file's first
  int64_t written = 0;               // samples given to the encoder
  bool sent_eof = false, input_done = false;

  Impl(AVFormatContext* output, const std::string& video, const std::string& audio)
      : out(output), video_path(video), input(audio, true) {}

  ~Impl() {
    if (swr) swr_free(&swr);
    if (fifo) av_audio_fifo_free(fifo);
    if (decoded) av_frame_free(&decoded);
    if (frame) av_frame_free(&frame);
    if (in_packet) av_packet_free(&in_packet);
    if (out_packet) av_packet_free(&out_packet);
    if (encoder) avcodec_free_context(&encoder);
  }

  [[noreturn]] void fail(const std::string& what, int code = 0) const {
    throw std::runtime_error("video '" + video_path + "': audio: " + what +
                             (code ? " (" + av_error(code) + ")" : std::string()));
  }

  void open(double start, bool pcm) {
    const AVCodecContext* dec = input.codec;
    // PCM keeps 8/16-bit sources at 16 bits and gives deeper ones (24, 32, float) 24 bits.
    const AVSampleFormat in_fmt = av_get_packed_sample_fmt(dec->sample_fmt);
    const bool deep = in_fmt != AV_SAMPLE_FMT_U8 && in_fmt != AV_SAMPLE_FMT_S16;
    const char* name = !pcm ? "aac" : deep ? "pcm_s24le" : "pcm_s16le";
    const AVCodec* codec = avcodec_find_encoder_by_name(name);
    if (!codec) fail(std::string("FFmpeg has no ") + name + " encoder");
    rate = 48000;
    if (pcm && dec->sample_rate > 0) rate = dec->sample_rate;
    for (const int* r = codec->supported_samplerates; !pcm && r && *r; ++r)
      if (*r == dec->sample_rate) rate = dec->sample_rate;
    channels = std::clamp(dec->ch_layout.nb_channels, 1, 2);
    format = !pcm ? AV_SAMPLE_FMT_FLTP : deep ? AV_SAMPLE_FMT_S32 : AV_SAMPLE_FMT_S16;
    planes = av_sample_fmt_is_planar(format) ? channels : 1;
    sample_bytes = av_get_bytes_per_sample(format);
    encoder = avcodec_alloc_context3(codec);
    if (!encoder) fail("avcodec_alloc_context3 failed");
    av_channel_layout_default(&encoder->ch_layout, channels);
    encoder->sample_fmt = format;
    encoder->sample_rate = rate;
    if (!pcm) encoder->bit_rate = 96000 * channels;
    if (deep) encoder->bits_per_raw_sample = 24;
    encoder->time_base = AVRational{1, rate};
    if (out->oformat->flags & AVFMT_GLOBALHEADER) encoder->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    int rc = avcodec_open2(encoder, codec, nullptr);
    if (rc < 0) fail(std::string("avcodec_open2(") + name + ") failed", rc);
    frame_size = encoder->frame_size > 0 ? encoder->frame_size : 1024;
    stream = avformat_new_stream(out, nullptr);
    if (!stream) fail("avformat_new_stream failed");
    rc = avcodec_parameters_from_context(stream->codecpar, encoder);
    if (rc < 0) fail("avcodec_parameters_from_context failed", rc);
    stream->time_base = encoder->time_base;

    AVChannelLayout in_layout{};
    if (dec->ch_layout.order == AV_CHANNEL_ORDER_UNSPEC || dec->ch_layout.nb_channels < 1) {
      av_channel_layout_default(&in_layout, std::max(1, dec->ch_layout.nb_channels));
    } else {
      av_channel_layout_copy(&in_layout, &dec->ch_layout);
    }
    rc = swr_alloc_set_opts2(&swr, &encoder->ch_layout, format, rate, &in_layout, dec->sample_fmt,
                             dec->sample_rate, 0, nullptr);
    av_channel_layout_uninit(&in_layout);
    if (rc < 0 || !swr) fail("swr_alloc_set_opts2 failed", rc);
    rc = swr_init(swr);
    if (rc < 0) fail("swr_init failed", rc);
    fifo = av_audio_fifo_alloc(format, channels, 4 * frame_size);
    decoded = av_frame_alloc();
    frame = av_frame_alloc();
    in_packet = av_packet_alloc();
    out_packet = av_packet_alloc();
    if (!fifo || !decoded || !frame || !in_packet || !out_packet) fail("out of memory");
    frame->format = format;
    av_channel_layout_copy(&frame->ch_layout, &encoder->ch_layout);
    frame->sample_rate = rate;
    frame->nb_samples = frame_size;
    rc = av_frame_get_buffer(frame, 0);
    if (rc < 0) fail("av_frame_get_buffer failed", rc);
    converted.resize(static_cast<size_t>(planes));
    if (start >= 0) {
      skip = std::llround(start * rate);
    } else {
      silence = std::llround(-start * rate);
    }
  }

  // Resamples `in` (null: what the resampler still holds) into the FIFO, dropping the samples
  // before the video's start.
  void convert(const AVFrame* in) {
    const int in_samples = in ? in->nb_samples : 0;
    const int room = swr_get_out_samples(swr, in_samples);
    if (room <= 0) return;
    const size_t stride = static_cast<size_t>(sample_bytes) * (planes == 1 ? channels : 1);
    uint8_t* out_planes[2] = {nullptr, nullptr};
    for (int c = 0; c < planes; ++c) {
      converted[static_cast<size_t>(c)].resize(static_cast<size_t>(room) * stride);
      out_planes[c] = converted[static_cast<size_t>(c)].data();
    }
    const int got =
        swr_convert(swr, out_planes, room,
                    in ? const_cast<const uint8_t**>(in->extended_data) : nullptr, in_samples);
    if (got < 0) fail("swr_convert failed", got);
    int from = 0;
    if (skip > 0) {
      from = static_cast<int>(std::min<int64_t>(skip, got));
      skip -= from;
    }
    if (got > from) {
      void* data[2] = {nullptr, nullptr};
      for (int c = 0; c < planes; ++c)
        data[c] = converted[static_cast<size_t>(c)].data() + static_cast<size_t>(from) * stride;
      if (av_audio_fifo_write(fifo, data, got - from) < got - from) fail("av_audio_fifo_write");
    }
  }

  // Decodes the next samples into the FIFO; false once the file is exhausted.
  bool decode_more() {
    if (input_done) return false;
    for (;;) {
      int rc = avcodec_receive_frame(input.codec, decoded);
      if (rc == 0) {
        convert(decoded);
        av_frame_unref(decoded);
        return true;
      }
      if (rc == AVERROR_EOF) {
        convert(nullptr);
        input_done = true;
        return true;
      }
      if (rc != AVERROR(EAGAIN))
        throw rigmap::InputError(input.path, "", "decoding the audio failed: " + av_error(rc));
      rc = av_read_frame(input.format, in_packet);
      if (rc < 0) {
        if (!sent_eof) avcodec_send_packet(input.codec, nullptr);
        sent_eof = true;
        continue;
      }
      if (in_packet->stream_index == input.stream) {
        rc = avcodec_send_packet(input.codec, in_packet);
        if (rc < 0 && rc != AVERROR(EAGAIN) && rc != AVERROR_INVALIDDATA) {
          av_packet_unref(in_packet);
          throw rigmap::InputError(input.path, "", "decoding the audio failed: " + av_error(rc));
        }
      }
      av_packet_unref(in_packet);
    }
  }

  // Encodes the next `n` samples: leading silence, then the file, then silence.
  void encode(int n) {
    frame->nb_samples = frame_size;
    int rc = av_frame_make_writable(frame);
    if (rc < 0) fail("av_frame_make_writable failed", rc);
    frame->nb_samples = n;
    av_samples_set_silence(frame->data, 0, n, channels, format);
    const size_t stride = static_cast<size_t>(sample_bytes) * (planes == 1 ? channels : 1);
    int filled = 0;
    while (filled < n) {
      if (silence > 0) {
        const int k = static_cast<int>(std::min<int64_t>(silence, n - filled));
        silence -= k;
        filled += k;
        continue;
      }
      const int available = av_audio_fifo_size(fifo);
      if (available > 0) {
        const int k = std::min(available, n - filled);
        void* data[2] = {nullptr, nullptr};
        for (int c = 0; c < planes; ++c)
          data[c] = frame->data[c] + static_cast<size_t>(filled) * stride;
        if (av_audio_fifo_read(fifo, data, k) < k) fail("av_audio_fifo_read");
        filled += k;
        continue;
      }
      if (!decode_more()) break;  // the rest stays silent
    }
    frame->pts = written;
    written += n;
    rc = avcodec_send_frame(encoder, frame);
    if (rc < 0) fail("avcodec_send_frame failed", rc);
    drain();
  }

  void drain() {
    for (;;) {
      const int rc = avcodec_receive_packet(encoder, out_packet);
      if (rc == AVERROR(EAGAIN) || rc == AVERROR_EOF) return;
      if (rc < 0) fail("avcodec_receive_packet failed", rc);
      av_packet_rescale_ts(out_packet, encoder->time_base, stream->time_base);
      out_packet->stream_index = stream->index;
      const int w = av_interleaved_write_frame(out, out_packet);
      if (w < 0) fail("av_interleaved_write_frame failed", w);
    }
  }

  int64_t samples_at(double seconds) const { return std::llround(seconds * rate); }
};

AudioTrack::AudioTrack(AVFormatContext* out, const std::string& video_path,
                       const std::string& audio_path, double start, bool pcm)
    : impl_(std::make_unique<Impl>(out, video_path, audio_path)) {
  impl_->open(start, pcm);
}

AudioTrack::~AudioTrack() = default;

void AudioTrack::write_until(double seconds) {
  const int64_t target = impl_->samples_at(seconds);
  while (impl_->written + impl_->frame_size <= target) impl_->encode(impl_->frame_size);
}

void AudioTrack::finish(double seconds) {
  write_until(seconds);
  const int64_t rest = impl_->samples_at(seconds) - impl_->written;
  if (rest > 0) impl_->encode(static_cast<int>(rest));
  const int rc = avcodec_send_frame(impl_->encoder, nullptr);
  if (rc < 0) impl_->fail("flushing the encoder failed", rc);
  impl_->drain();
}

}  // namespace render
