// Recognizing the trackers' exports by content (trackers.h), for sequence_io's sniffing.
#include <string_view>

#include "sequence/trackers.h"

namespace retarget {

namespace {

// Keys are looked for in the start of a file only: Audio2Face writes its scalar keys first and
// MediaPipe dumps name their categories in the first frame.
constexpr size_t kSniffBytes = 65536;

char first_non_space(std::string_view text) {
  if (text.compare(0, 3, "\xEF\xBB\xBF") == 0) text.remove_prefix(3);
  for (char c : text) {
    if (c != ' ' && c != '\t' && c != '\r' && c != '\n') return c;
  }
  return 0;
}

bool has_key(std::string_view text, std::string_view quoted_key) {
  return text.substr(0, kSniffBytes).find(quoted_key) != std::string_view::npos;
}

}  // namespace

bool looks_like_audio2face(const std::string& text) {
  return first_non_space(text) == '{' &&
         (has_key(text, "\"facsNames\"") || has_key(text, "\"weightMat\"") ||
          has_key(text, "\"exportFps\""));
}

bool looks_like_mediapipe(const std::string& text) {
  const char c = first_non_space(text);
  return (c == '[' || c == '{') && has_key(text, "\"categoryName\"");
}

}  // namespace retarget
