// NVIDIA Audio2Face blendshape JSON (trackers.h).
#include <set>
#include <vector>

#include "json_cursor.h"
#include "sequence/error.h"
#include "sequence/trackers.h"
#include "text_input.h"

namespace retarget {

using detail::JsonCursor;
using detail::quote;

namespace {

struct Position {
  int line = 0, column = 0;
};

Position here(JsonCursor& json) { return {json.line(), json.column()}; }

}  // namespace

Sequence parse_audio2face(const std::string& text, const std::string& file,
                          const ReadOptions& options) {
  JsonCursor json(text, file);
  if (json.at_end()) throw InputError(file, 0, 0, "file is empty, expected an Audio2Face JSON");
  json.begin_object("the file");
  std::set<std::string> seen;
  double export_fps = 0;
  long long num_poses = -1, num_frames = -1;
  Position fps_at, poses_at, frames_at, names_at, matrix_at;
  std::vector<std::string> names;
  std::vector<double> weights;      // rows one after another
  std::vector<size_t> row_widths;   // values in each row
  std::vector<Position> row_at;     // where each row starts
  std::vector<std::string> joints;  // skipped, named in a note
  std::string key;
  while (json.next_key(key)) {
    if (!seen.insert(key).second) json.fail("key " + quote(key) + " appears twice");
    if (key == "exportFps") {
      fps_at = here(json);
      export_fps = json.number("exportFps");
      if (export_fps <= 0) {
        json.fail_at(fps_at.line, fps_at.column,
                     "exportFps is " + detail::format_double(export_fps) +
                         ", expected a frame rate above 0");
      }
    } else if (key == "numPoses" || key == "numFrames") {
      Position& at = key == "numPoses" ? poses_at : frames_at;
      at = here(json);
      const long long v = json.integer(key);
      if (v < 0) json.fail_at(at.line, at.column, key + " is negative, expected a count");
      (key == "numPoses" ? num_poses : num_frames) = v;
    } else if (key == "facsNames") {
      names_at = here(json);
      json.begin_array("facsNames");
      std::set<std::string> unique;
      while (json.next_item()) {
        const Position at = here(json);
        std::string name = json.string("facsNames[" + std::to_string(names.size()) + "]");
        if (name.empty()) json.fail_at(at.line, at.column, "empty name in facsNames");
        if (!unique.insert(name).second) {
          json.fail_at(at.line, at.column, "duplicate name " + quote(name) + " in facsNames");
        }
        if (names.size() >= detail::kMaxChannels) {
          json.fail_at(at.line, at.column,
                       "facsNames holds more than the " + std::to_string(detail::kMaxChannels) +
                           " channels a sequence may hold");
        }
        names.push_back(std::move(name));
      }
    } else if (key == "weightMat") {
      matrix_at = here(json);
      json.begin_array("weightMat");
      while (json.next_item()) {
        const std::string row = "weightMat[" + std::to_string(row_widths.size()) + "]";
        row_at.push_back(here(json));
        json.begin_array(row);
        size_t width = 0;
        while (json.next_item()) {
          weights.push_back(json.number(row + "[" + std::to_string(width) + "]"));
          ++width;
        }
        row_widths.push_back(width);
      }
    } else if (key == "joints") {
      json.begin_array("joints");
      while (json.next_item())
        joints.push_back(json.string("joints[" + std::to_string(joints.size()) + "]"));
    } else {
      json.skip_value();
    }
  }
  if (!json.at_end()) json.fail("text after the closing '}', expected the end of the file");

  if (!seen.count("exportFps")) {
    throw InputError(file, 1, 1, "no exportFps key, expected the frame rate of the export");
  }
  if (!seen.count("facsNames")) {
    throw InputError(file, 1, 1, "no facsNames key, expected the names of the blendshapes");
  }
  if (!seen.count("weightMat")) {
    throw InputError(file, 1, 1, "no weightMat key, expected the weights (frames x poses)");
  }
  if (names.empty()) {
    throw InputError(file, names_at.line, names_at.column,
                     "facsNames is empty, expected at least one blendshape name");
  }
  if (num_poses >= 0 && num_poses != static_cast<long long>(names.size())) {
    throw InputError(file, poses_at.line, poses_at.column,
                     "numPoses is " + std::to_string(num_poses) + " but facsNames holds " +
                         std::to_string(names.size()) + " names");
  }
  if (num_frames >= 0 && num_frames != static_cast<long long>(row_widths.size())) {
    throw InputError(file, frames_at.line, frames_at.column,
                     "numFrames is " + std::to_string(num_frames) + " but weightMat holds " +
                         std::to_string(row_widths.size()) + " rows");
  }
  if (row_widths.empty()) {
    throw InputError(file, matrix_at.line, matrix_at.column,
                     "weightMat is empty, expected at least one frame");
  }
  for (size_t r = 0; r < row_widths.size(); ++r) {
    if (row_widths[r] != names.size()) {
      throw InputError(file, row_at[r].line, row_at[r].column,
                       "weightMat row " + std::to_string(r) + " holds " +
                           std::to_string(row_widths[r]) + " weights, expected " +
                           std::to_string(names.size()) + " (one per facsNames entry)");
    }
  }

  Sequence seq;
  seq.format = "audio2face";
  seq.channels = std::move(names);
  const int n = static_cast<int>(row_widths.size()), c = static_cast<int>(seq.channels.size());
  seq.values =
      Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
          weights.data(), n, c);
  seq.frames.resize(n);
  for (int r = 0; r < n; ++r) seq.frames[r] = r;
  seq.valid.assign(n, 1);
  if (options.fps > 0) {
    seq.fps = options.fps;
    seq.notes.push_back("frame rate: exportFps " + detail::format_double(export_fps) +
                        "; overridden: " + detail::format_double(options.fps) + " fps");
  } else {
    seq.fps = export_fps;
    seq.notes.push_back("frame rate from exportFps: " + detail::format_double(export_fps) + " fps");
  }
  if (!joints.empty() || seen.count("rotations") || seen.count("translations")) {
    std::string list;
    for (size_t i = 0; i < joints.size() && i < 8; ++i) list += (i ? ", " : "") + joints[i];
    if (joints.size() > 8) list += ", ...";
    seq.notes.push_back("joint transforms left out (" + std::to_string(joints.size()) +
                        " joint(s)" + (list.empty() ? "" : ": " + list) +
                        "): rigmap reads the blendshape weights");
  }
  return seq;
}

}  // namespace retarget
