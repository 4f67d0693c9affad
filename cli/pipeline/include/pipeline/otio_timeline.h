#pragma once
// `rigmap timeline`: several jobs' review clips as one OpenTimelineIO timeline (plain OTIO JSON,
// which OpenRV and editorial tools open): one video track of one clip per shot, in shot order,
// each an external reference to the shot's movie whose available range starts at the movie's
// first timecode. Built from each folder's review.json (pipeline/review_sidecar.h).

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pipeline/review_sidecar.h"

namespace pipeline {

// The sidecars of `dirs` (job output folders, or review.json files) in shot order: by shot, then
// version, numbers in names compared as numbers (sh9 before sh10); equal ones in the order
// given. Throws UsageError naming the file of a folder without a readable sidecar, or whose
// sidecar names no movie or a movie that does not exist.
std::vector<ReviewSidecar> read_shots(const std::vector<std::string>& dirs);

// The timeline of `shots` (in that order), named `name`.
nlohmann::json otio_timeline(const std::vector<ReviewSidecar>& shots, const std::string& name);

// A file:// URL of an absolute path (percent-encoding what a URL path may not hold).
std::string file_url(const std::string& path);

// Reads the sidecars of `dirs` and writes their timeline to `out` (.otio) atomically; the
// timeline's name is `name`, or the file's name without its extension. Returns the shots.
std::vector<ReviewSidecar> write_otio_timeline(const std::vector<std::string>& dirs,
                                               const std::string& out, std::string name = "");

}  // namespace pipeline
