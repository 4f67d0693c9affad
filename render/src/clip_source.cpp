#include "render/clip_source.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

namespace render {

namespace fs = std::filesystem;

SourceKind source_kind(const std::string& path) {
  std::string extension = fs::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char letter) { return std::tolower(letter); });
  for (const char* video : {".mov", ".mp4", ".mkv", ".avi", ".m4v"}) {
    if (extension == video) return SourceKind::video;
  }
  if (fs::is_directory(path) || path.find('%') != std::string::npos) return SourceKind::images;
  return SourceKind::track;
}

std::string image_source_pattern(const std::string& path) {
  return fs::is_directory(path) ? (fs::path(path) / "frame_%05d.png").string() : path;
}

}  // namespace render
