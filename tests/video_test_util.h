#pragma once
// Videos of a known pattern for the tests of the video reader: grey frames in which every pixel
// has its own value, encoded losslessly, so that a decoded frame can be checked pixel by pixel
// (its last columns and rows included).

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "render/frame_sink.h"
#include "render/image.h"

namespace video_test {

// The grey value of pixel (x, y) of frame `frame`: it changes along rows, columns and frames.
inline uint8_t grey(int x, int y, int frame) {
  return static_cast<uint8_t>(32 + (x * 5 + y * 3 + frame * 23) % 192);
}

inline render::Image grey_frame(int width, int height, int frame) {
  render::Image image(width, height);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      uint8_t* p = image.pixel(x, y);
      p[0] = p[1] = p[2] = grey(x, y, frame);
    }
  }
  return image;
}

// `frames` grey frames of width x height (even: rigmap's encoder pads odd sizes) through rigmap's
// H.264 sink, lossless (crf 0): yuv420p, whose conversion to RGBA swscale does with SIMD code.
inline void write_grey_video(const std::string& path, int width, int height, int frames) {
  render::VideoOptions options;
  options.path = path;
  options.fps = {30, 1};
  options.crf = 0;
  auto sink = render::make_video_sink(width, height, options);
  for (int f = 0; f < frames; ++f) sink->write(grey_frame(width, height, f), f);
  sink->finish();
}

// The same frames of any size (odd ones, width 1) through the ffmpeg command: libx264 lossless,
// yuv444p. False when ffmpeg is not installed or fails.
inline bool ffmpeg_grey_video(const std::string& path, int width, int height, int frames) {
  const std::string raw = path + ".gray";
  {
    std::ofstream out(raw, std::ios::binary);
    for (int f = 0; f < frames; ++f)
      for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) out.put(static_cast<char>(grey(x, y, f)));
  }
  const std::string size = std::to_string(width) + "x" + std::to_string(height);
  const int status = std::system(
      ("ffmpeg -v error -y -f rawvideo -pix_fmt gray -s " + size + " -r 30 -i '" + raw +
       "' -c:v libx264 -qp 0 -preset ultrafast -pix_fmt yuv444p '" + path + "' > /dev/null 2>&1")
          .c_str());
  std::remove(raw.c_str());
  return status == 0;
}

// Empty when the width x height region of `image` at (x0, y0) shows grey frame `frame` within
// `tolerance` (every channel; alpha 255 where `alpha`), else the first pixel that does not.
inline std::string grey_mismatch(const render::Image& image, int x0, int y0, int width, int height,
                                 int frame, int tolerance, bool alpha = true) {
  if (x0 + width > image.width || y0 + height > image.height) {
    return "image of " + std::to_string(image.width) + "x" + std::to_string(image.height);
  }
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const uint8_t* p = image.pixel(x0 + x, y0 + y);
      const int want = grey(x, y, frame);
      bool ok = !alpha || p[3] == 255;
      for (int c = 0; c < 3; ++c) ok = ok && std::abs(p[c] - want) <= tolerance;
      if (!ok) {
        return "pixel (" + std::to_string(x) + ", " + std::to_string(y) + ") of frame " +
               std::to_string(frame) + " is " + std::to_string(p[0]) + "," + std::to_string(p[1]) +
               "," + std::to_string(p[2]) + "," + std::to_string(p[3]) + ", expected grey " +
               std::to_string(want);
      }
    }
  }
  return {};
}

}  // namespace video_test
