#pragma once
// A click track for the sound tests: a WAV written by the test, silent but for a click at a
// known time, optionally a Broadcast WAV whose bext chunk gives its start time of day.

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace audio_test {

constexpr int kRate = 48000;

inline void put32(std::string& s, uint32_t v) {
  for (int i = 0; i < 4; ++i) s += static_cast<char>((v >> (8 * i)) & 0xff);
}
inline void put16(std::string& s, uint16_t v) {
  s += static_cast<char>(v & 0xff);
  s += static_cast<char>(v >> 8);
}

// A mono 16-bit WAV of `seconds` of silence with a 5 ms click at `click` seconds; with
// `time_reference` >= 0 a bext chunk gives its first sample's time (seconds since midnight).
inline void write_click_wav(const std::filesystem::path& path, double seconds, double click,
                            double time_reference = -1) {
  const int n = static_cast<int>(seconds * kRate);
  const int at = static_cast<int>(std::lround(click * kRate));
  std::string pcm;
  for (int i = 0; i < n; ++i) put16(pcm, i >= at && i < at + kRate / 200 ? 30000 : 0);
  std::string body = "WAVE";
  if (time_reference >= 0) {
    std::string bext(256 + 32 + 32 + 10 + 8, '\0');
    const auto samples = static_cast<uint64_t>(std::llround(time_reference * kRate));
    put32(bext, static_cast<uint32_t>(samples & 0xffffffffu));
    put32(bext, static_cast<uint32_t>(samples >> 32));
    put16(bext, 1);
    bext += std::string(64 + 10 + 180, '\0');
    body += "bext";
    put32(body, static_cast<uint32_t>(bext.size()));
    body += bext;
  }
  body += "fmt ";
  put32(body, 16);
  put16(body, 1);
  put16(body, 1);
  put32(body, kRate);
  put32(body, kRate * 2);
  put16(body, 2);
  put16(body, 16);
  body += "data";
  put32(body, static_cast<uint32_t>(pcm.size()));
  body += pcm;
  std::ofstream out(path, std::ios::binary);
  out << "RIFF";
  std::string size;
  put32(size, static_cast<uint32_t>(body.size()));
  out << size << body;
}

}  // namespace audio_test
