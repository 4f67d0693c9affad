// review.json: what a finished clip is, for review tools and trackers (review_sidecar.h).
#include "pipeline/review_sidecar.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "base/atomic_file.h"
#include "pipeline/stages.h"
#include "render/frame_sink.h"
#include "render/timeline.h"

namespace pipeline {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// `path` relative to `dir` when it lies inside it, else absolute.
std::string relative_inside(const std::string& path, const std::string& dir) {
  const fs::path absolute = fs::absolute(path).lexically_normal();
  const fs::path relative = absolute.lexically_relative(fs::absolute(dir).lexically_normal());
  if (relative.empty() || *relative.begin() == "..") return absolute.generic_string();
  return relative.generic_string();
}

std::string extension_of(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  if (!ext.empty()) ext.erase(0, 1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

}  // namespace

json review_sidecar(const ClipInfo& clip, const ReviewMedia& media) {
  const ClipReview& review = clip.review;
  const int64_t first = clip.frames.empty() ? 0 : clip.frames.front();
  const int64_t last = clip.frames.empty() ? 0 : clip.frames.back();
  const auto count = static_cast<int64_t>(clip.frames.size());
  const int lead_in = media.slate ? 1 : 0;
  // Timecode out: the last frame's, as the frame range's last frame is (the clip's frames are
  // one a frame on the video's clock, whatever their numbers).
  const std::string timecode_out =
      clip.timecode.empty() || count == 0
          ? ""
          : render::timecode_frames_before(clip.timecode, -static_cast<int>(count - 1), clip.fps);
  const std::string frame_range = std::to_string(first) + "-" + std::to_string(last);

  json methods = json::array();
  std::string captions;
  for (const auto& [name, caption] : review.methods) {
    methods.push_back({{"name", name}, {"caption", caption}});
    captions += (captions.empty() ? "" : ", ") + caption;
  }
  json movie = nullptr, movie_absolute = nullptr, frames = nullptr, frames_absolute = nullptr;
  if (!media.movie.empty()) {
    movie = relative_inside(media.movie, media.dir);
    movie_absolute = fs::absolute(media.movie).lexically_normal().generic_string();
  }
  const fs::path frames_dir = fs::path(media.dir) / clip.frames_dir;
  if (count > 0 &&
      fs::is_regular_file(frames_dir / render::format_frame_name(clip.pattern, first))) {
    const std::string pattern = (frames_dir / clip.pattern).string();
    frames = relative_inside(pattern, media.dir);
    frames_absolute = fs::absolute(pattern).lexically_normal().generic_string();
  }
  const std::string container = media.movie.empty() ? "" : extension_of(media.movie);

  json sidecar = {{"format", "rigmap-review"},
                  {"format_version", 1},
                  {"shot", review.shot},
                  {"version", review.version},
                  {"first_frame", first},
                  {"last_frame", last},
                  {"frame_count", count},
                  {"frame_range", frame_range},
                  {"fps", clip.fps},
                  {"timecode_in", clip.timecode},
                  {"timecode_out", timecode_out},
                  {"width", media.width},
                  {"height", media.height},
                  {"codec", media.movie.empty() ? "" : media.codec},
                  {"container", container},
                  {"movie", movie},
                  {"frames", frames},
                  {"slate", media.slate},
                  {"methods", methods},
                  {"source", review.source},
                  {"character", review.character},
                  {"rigmap_version", RIGMAP_VERSION}};
  // ShotGrid: a Version's fields, as sg.create("Version", {...}) takes them (with the project
  // and the shot's entity added by the caller).
  sidecar["shotgrid"] = {
      {"code", review.version.empty() ? review.shot : review.shot + "_" + review.version},
      {"description", "rigmap " + std::string(RIGMAP_VERSION) + ": " + captions},
      {"sg_path_to_movie", movie_absolute},
      {"sg_path_to_frames", frames_absolute},
      {"sg_first_frame", first},
      {"sg_last_frame", last},
      {"frame_count", count},
      {"frame_range", frame_range},
      {"sg_uploaded_movie_frame_rate", clip.fps},
      {"sg_movie_has_slate", media.slate},
      {"sg_frames_have_slate", false}};
  // ftrack: the metadata of an ftrackreview-mp4 component (its "ftr_meta", JSON text there): the
  // movie's frames numbered from frameIn, the slate included.
  const int64_t frame_in = first - lead_in;
  sidecar["ftrack"] = {{"component", "ftrackreview-mp4"},
                       {"ftr_meta",
                        {{"frameIn", frame_in},
                         {"frameOut", frame_in + count + lead_in - 1},
                         {"frameRate", clip.fps},
                         {"width", media.width},
                         {"height", media.height}}}};
  return sidecar;
}

std::string write_review_sidecar(const ClipInfo& clip, const ReviewMedia& media) {
  const std::string path = (fs::path(media.dir) / kReviewSidecarName).string();
  const json sidecar = review_sidecar(clip, media);
  rigmap::write_file_atomically(path, [&](std::ostream& out) { out << sidecar.dump(2) << '\n'; });
  return path;
}

}  // namespace pipeline
