#pragma once
// What the FFmpeg readers and writers of video.cpp and audio.cpp share.

#include <string>

struct AVFormatContext;
struct AVCodecContext;

namespace render {

// FFmpeg's text for an error code (av_strerror).
std::string av_error(int code);

// Opens `path` and its best stream of `type` (an AVMediaType); with `codec`, also that stream's
// decoder into *codec. Returns the stream's index. Throws rigmap::InputError naming the file when
// it cannot be opened, has no such stream (`missing` says so) or no decoder for it; the caller
// frees *format and *codec, also after a throw.
int open_media_stream(const std::string& path, int type, const std::string& missing,
                      AVFormatContext** format, AVCodecContext** codec);

}  // namespace render
