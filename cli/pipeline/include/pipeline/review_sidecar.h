#pragma once
// review.json, the review sidecar written beside a job's outputs (by `rigmap run` over the whole
// clip, and by `rigmap encode`, a farm run's last step): the shot and version, the frame range,
// rate, timecode in and out, size, codec and container, the media's paths, the methods shown and
// the rigmap version, with the same facts under the names ShotGrid's Version fields and ftrack's
// review component take (docs/jobs.md, "The review sidecar"). `rigmap timeline` reads them back
// (pipeline/otio_timeline.h).

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace pipeline {

struct ClipInfo;

constexpr const char* kReviewSidecarName = "review.json";

// The media a sidecar describes.
struct ReviewMedia {
  std::string dir;    // the outputs folder: review.json goes here, its paths are relative to it
  std::string movie;  // the video ("" = none)
  std::string codec = "h264";
  int width = 0, height = 0;  // the video's (and the frames') size
  bool slate = false;         // the video's first frame is a slate (render.slate)
};

// The sidecar of a clip (its clip.json, the review block included) and its media. The frames'
// pattern is named when the clip's first frame is on disk.
nlohmann::json review_sidecar(const ClipInfo& clip, const ReviewMedia& media);
// Writes media.dir/review.json atomically; returns its path.
std::string write_review_sidecar(const ClipInfo& clip, const ReviewMedia& media);

// A sidecar read back.
struct ReviewSidecar {
  std::string path;  // the review.json
  std::string shot, version;
  int64_t first_frame = 0, last_frame = 0, frame_count = 0;
  double fps = 0.0;
  std::string timecode_in, timecode_out;  // "" when the clip has no timecode
  int width = 0, height = 0;
  std::string codec, container;
  std::string movie, frames;  // absolute ("" = none)
  bool slate = false;
  std::vector<std::string> methods;  // the captions
};
// Reads DIR/review.json, or the review.json `path` names. Throws UsageError naming the file when
// it is missing, not JSON, or lacks a field (or one of the wrong type).
ReviewSidecar read_review_sidecar(const std::string& path);

}  // namespace pipeline
