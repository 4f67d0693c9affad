// review.json read back, and the OpenTimelineIO timeline of several shots (otio_timeline.h).
// Nothing here renders: `rigmap timeline` runs in the light executable.
#include "pipeline/otio_timeline.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "base/atomic_file.h"
#include "pipeline/global.h"
#include "render/timeline.h"

namespace pipeline {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// a < b with runs of digits compared as numbers: "sh9" < "sh10".
bool natural_less(const std::string& a, const std::string& b) {
  size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    const bool da = std::isdigit(static_cast<unsigned char>(a[i])) != 0;
    const bool db = std::isdigit(static_cast<unsigned char>(b[j])) != 0;
    if (da && db) {
      size_t ei = i, ej = j;
      while (ei < a.size() && std::isdigit(static_cast<unsigned char>(a[ei]))) ++ei;
      while (ej < b.size() && std::isdigit(static_cast<unsigned char>(b[ej]))) ++ej;
      std::string na = a.substr(i, ei - i), nb = b.substr(j, ej - j);
      na.erase(0, std::min(na.find_first_not_of('0'), na.size()));
      nb.erase(0, std::min(nb.find_first_not_of('0'), nb.size()));
      if (na.size() != nb.size()) return na.size() < nb.size();
      if (na != nb) return na < nb;
      i = ei;
      j = ej;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i;
      ++j;
    }
  }
  return a.size() - i < b.size() - j;
}

json rational_time(double value, double rate) {
  return {{"OTIO_SCHEMA", "RationalTime.1"}, {"rate", rate}, {"value", value}};
}

json time_range(double start, double duration, double rate) {
  return {{"OTIO_SCHEMA", "TimeRange.1"},
          {"duration", rational_time(duration, rate)},
          {"start_time", rational_time(start, rate)}};
}

// The fields every OTIO item (a stack, a track) has, around its children.
json composition(const char* schema, const std::string& name, json children) {
  return {{"OTIO_SCHEMA", schema},   {"metadata", json::object()},     {"name", name},
          {"source_range", nullptr}, {"effects", json::array()},       {"markers", json::array()},
          {"enabled", true},         {"children", std::move(children)}};
}

json clip_of(const ReviewSidecar& shot) {
  long long in = 0;  // the clip's first frame on the timecode clock (0 without a timecode)
  if (!shot.timecode_in.empty()) render::parse_timecode(shot.timecode_in, shot.fps, in);
  const int lead_in = shot.slate ? 1 : 0;
  const double rate = shot.fps;
  json reference = {
      {"OTIO_SCHEMA", "ExternalReference.1"},
      {"metadata", json::object()},
      {"name", fs::path(shot.movie).filename().string()},
      // The whole movie, from its first frame's timecode (the slate's, when it has one).
      {"available_range", time_range(static_cast<double>(in - lead_in),
                                     static_cast<double>(shot.frame_count + lead_in), rate)},
      {"available_image_bounds", nullptr},
      {"target_url", file_url(shot.movie)}};
  json methods = json::array();
  for (const std::string& m : shot.methods) methods.push_back(m);
  return {{"OTIO_SCHEMA", "Clip.2"},
          {"metadata",
           {{"rigmap",
             {{"review", shot.path},
              {"shot", shot.shot},
              {"version", shot.version},
              {"first_frame", shot.first_frame},
              {"last_frame", shot.last_frame},
              {"methods", methods}}}}},
          {"name", shot.version.empty() ? shot.shot : shot.shot + " " + shot.version},
          // The clip's frames, the slate left out.
          {"source_range",
           time_range(static_cast<double>(in), static_cast<double>(shot.frame_count), rate)},
          {"effects", json::array()},
          {"markers", json::array()},
          {"enabled", true},
          {"media_references", {{"DEFAULT_MEDIA", reference}}},
          {"active_media_reference_key", "DEFAULT_MEDIA"}};
}

// `path` resolved against the sidecar's folder, absolute ("" stays "").
std::string media_path(const json& value, const fs::path& folder) {
  if (value.is_null()) return "";
  const fs::path p(value.get<std::string>());
  return (p.is_absolute() ? p : folder / p).lexically_normal().generic_string();
}

}  // namespace

ReviewSidecar read_review_sidecar(const std::string& path) {
  std::error_code error;
  const fs::path file =
      fs::is_directory(path, error) ? fs::path(path) / kReviewSidecarName : fs::path(path);
  ReviewSidecar shot;
  shot.path = fs::absolute(file).lexically_normal().generic_string();
  std::ifstream in(file);
  if (!in) {
    throw UsageError(file.string() +
                     ": missing (a job's output folder holds it once its clip is finished: "
                     "rigmap run over the whole clip, or rigmap encode)");
  }
  json j;
  try {
    j = json::parse(in);
  } catch (const json::exception& e) {
    throw UsageError(file.string() + ": not JSON: " + e.what());
  }
  try {
    if (j.at("format").get<std::string>() != "rigmap-review")
      throw UsageError(file.string() + ": not a rigmap review sidecar (format is " +
                       j["format"].dump() + ")");
    const fs::path folder = file.parent_path().empty() ? fs::path(".") : file.parent_path();
    shot.shot = j.at("shot").get<std::string>();
    shot.version = j.at("version").get<std::string>();
    shot.first_frame = j.at("first_frame").get<int64_t>();
    shot.last_frame = j.at("last_frame").get<int64_t>();
    shot.frame_count = j.at("frame_count").get<int64_t>();
    shot.fps = j.at("fps").get<double>();
    shot.timecode_in = j.at("timecode_in").get<std::string>();
    shot.timecode_out = j.at("timecode_out").get<std::string>();
    shot.width = j.at("width").get<int>();
    shot.height = j.at("height").get<int>();
    shot.codec = j.at("codec").get<std::string>();
    shot.container = j.at("container").get<std::string>();
    shot.movie = media_path(j.at("movie"), fs::absolute(folder));
    shot.frames = media_path(j.at("frames"), fs::absolute(folder));
    shot.slate = j.at("slate").get<bool>();
    for (const json& m : j.at("methods"))
      shot.methods.push_back(m.at("caption").get<std::string>());
  } catch (const json::exception& e) {
    throw UsageError(file.string() + ": not a rigmap review sidecar: " + e.what());
  }
  if (!(shot.fps > 0.0) || shot.frame_count < 0)
    throw UsageError(file.string() + ": not a rigmap review sidecar: fps " +
                     std::to_string(shot.fps) + ", frame_count " +
                     std::to_string(shot.frame_count));
  return shot;
}

std::vector<ReviewSidecar> read_shots(const std::vector<std::string>& dirs) {
  if (dirs.empty()) throw UsageError("timeline: no job output folders given");
  std::vector<ReviewSidecar> shots;
  for (const std::string& dir : dirs) {
    ReviewSidecar shot = read_review_sidecar(dir);
    if (shot.movie.empty())
      throw UsageError(shot.path + ": names no movie (the job wrote no video: outputs.video)");
    std::error_code error;
    if (!fs::is_regular_file(shot.movie, error))
      throw UsageError(shot.path + ": its movie " + shot.movie + " does not exist");
    shots.push_back(std::move(shot));
  }
  std::stable_sort(shots.begin(), shots.end(), [](const ReviewSidecar& a, const ReviewSidecar& b) {
    if (a.shot != b.shot) return natural_less(a.shot, b.shot);
    return natural_less(a.version, b.version);
  });
  return shots;
}

json otio_timeline(const std::vector<ReviewSidecar>& shots, const std::string& name) {
  json clips = json::array();
  for (const ReviewSidecar& shot : shots) clips.push_back(clip_of(shot));
  json track = composition("Track.1", "rigmap", std::move(clips));
  track["kind"] = "Video";
  json stack = composition("Stack.1", "tracks", json::array({std::move(track)}));
  return {{"OTIO_SCHEMA", "Timeline.1"},
          {"metadata", {{"rigmap", {{"version", RIGMAP_VERSION}}}}},
          {"name", name},
          {"global_start_time", nullptr},
          {"tracks", std::move(stack)}};
}

std::string file_url(const std::string& path) {
  const std::string absolute = fs::absolute(path).lexically_normal().generic_string();
  std::string url = "file://";
  for (unsigned char c : absolute) {
    if (std::isalnum(c) || c == '/' || c == '-' || c == '.' || c == '_' || c == '~') {
      url += static_cast<char>(c);
    } else {
      char hex[4];
      std::snprintf(hex, sizeof hex, "%%%02X", c);
      url += hex;
    }
  }
  return url;
}

std::vector<ReviewSidecar> write_otio_timeline(const std::vector<std::string>& dirs,
                                               const std::string& out, std::string name) {
  std::vector<ReviewSidecar> shots = read_shots(dirs);
  if (name.empty()) name = fs::path(out).stem().string();
  const json timeline = otio_timeline(shots, name);
  rigmap::write_file_atomically(out, [&](std::ostream& s) { s << timeline.dump(4) << '\n'; });
  return shots;
}

}  // namespace pipeline
