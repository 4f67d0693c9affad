// OpenFace 2 CSV (trackers.h).
#include <cmath>
#include <map>
#include <set>

#include "sequence/error.h"
#include "sequence/livelinkface.h"
#include "sequence/trackers.h"
#include "text_input.h"

namespace retarget {

using detail::Cell;
using detail::Line;
using detail::quote;

namespace {

// Number of metadata columns a header starts with: 5 (OpenFace 2), 4 (OpenFace 1, no face_id),
// or 0 when it is not an OpenFace header.
int metadata_columns(const std::vector<Cell>& cells) {
  auto is = [&](size_t i, const char* name) { return i < cells.size() && cells[i].text == name; };
  if (!is(0, "frame")) return 0;
  if (is(1, "face_id") && is(2, "timestamp") && is(3, "confidence") && is(4, "success")) return 5;
  if (is(1, "timestamp") && is(2, "confidence") && is(3, "success")) return 4;
  return 0;
}

bool is_digits(std::string_view s) {
  if (s.empty()) return false;
  for (char c : s) {
    if (c < '0' || c > '9') return false;
  }
  return true;
}

// `AU12_r` -> "AU12" with kind 'r'; `AU12_c` -> 'c'; otherwise 0.
char action_unit(std::string_view name, std::string& au) {
  if (name.size() < 5 || name.compare(0, 2, "AU") != 0) return 0;
  const char kind = name.back();
  if (name[name.size() - 2] != '_' || (kind != 'r' && kind != 'c')) return 0;
  if (!is_digits(name.substr(2, name.size() - 4))) return 0;
  au = std::string(name.substr(0, name.size() - 2));
  return kind;
}

bool is_kept_angle(std::string_view name) {
  return name == "gaze_angle_x" || name == "gaze_angle_y" || name == "pose_Rx" ||
         name == "pose_Ry" || name == "pose_Rz";
}

}  // namespace

bool is_openface_header(const std::string& first_line) {
  Line line{first_line, 1};
  return metadata_columns(detail::split_cells(line)) > 0;
}

Sequence parse_openface(const std::string& text, const std::string& file,
                        const ReadOptions& options) {
  const std::vector<Line> lines = detail::split_lines(text);
  const size_t first = detail::header_line_index(lines, file);
  const Line& header_line = lines[first];
  const std::vector<Cell> header = detail::split_cells(header_line);
  const int meta = metadata_columns(header);
  if (meta == 0) {
    throw InputError(file, header_line.number, 1,
                     "not an OpenFace header: expected 'frame, face_id, timestamp, confidence, "
                     "success, ...'");
  }
  const int col_face = meta == 5 ? 1 : -1, col_time = meta - 3, col_conf = meta - 2,
            col_success = meta - 1;

  Sequence seq;
  seq.format = "openface";
  std::vector<int> kept;      // header columns read as channels
  std::vector<int> presence;  // AUxx_c columns, checked to be 0 or 1
  int aus = 0, skipped = 0;
  std::set<std::string> names;
  for (size_t i = meta; i < header.size(); ++i) {
    const Cell& cell = header[i];
    if (cell.text.empty()) {
      throw InputError(file, header_line.number, cell.column,
                       "empty column name in header column " + std::to_string(i + 1));
    }
    std::string au;
    const char kind = action_unit(cell.text, au);
    std::string name;
    if (kind == 'r') {
      name = au;
      ++aus;
    } else if (kind == 'c') {
      presence.push_back(static_cast<int>(i));
      continue;
    } else if (is_kept_angle(cell.text)) {
      name = std::string(cell.text);
    } else {
      ++skipped;
      continue;
    }
    if (!names.insert(name).second) {
      throw InputError(file, header_line.number, cell.column,
                       "column " + quote(cell.text) + " appears twice");
    }
    kept.push_back(static_cast<int>(i));
    seq.channels.push_back(name);
  }
  if (kept.empty()) {
    throw InputError(file, header_line.number, 0,
                     "no AU intensity (AUxx_r), gaze angle or head rotation (pose_R*) columns, "
                     "expected OpenFace run with its action units (-aus) or pose");
  }

  const int c = static_cast<int>(kept.size());
  const int expected_cells = static_cast<int>(header.size());
  std::vector<double> row_values;
  std::vector<double> times;
  std::vector<int64_t> frames;
  std::vector<int> row_lines;
  std::map<long long, int> rows_per_face;
  long long face = options.face;
  int low_confidence = 0, failed = 0;
  auto number = [&](const Line& line, const Cell& cell, const std::string& what) {
    double v;
    bool special;
    if (!detail::parse_double(cell.text, v, special)) {
      throw InputError(
          file, line.number, cell.column,
          what + ": found " +
              (cell.text.empty() ? std::string("an empty cell")
                                 : quote(cell.text) + (special ? " (not finite)" : "")) +
              ", expected a finite number");
    }
    return v;
  };
  auto integer = [&](const Line& line, const Cell& cell, const std::string& what, long long min) {
    long long v;
    if (!detail::parse_int64(cell.text, v) || v < min) {
      throw InputError(
          file, line.number, cell.column,
          what + " " + quote(cell.text) + " is not an integer >= " + std::to_string(min));
    }
    return v;
  };
  for (size_t li = first + 1; li < lines.size(); ++li) {
    const Line& line = lines[li];
    if (detail::is_blank(line.text)) continue;
    const std::vector<Cell> cells = detail::split_cells(line);
    if (static_cast<int>(cells.size()) != expected_cells) {
      const int column = static_cast<int>(cells.size()) > expected_cells
                             ? cells[expected_cells].column
                             : static_cast<int>(line.text.size()) + 1;
      throw InputError(file, line.number, column,
                       "found " + std::to_string(cells.size()) + " cells, expected " +
                           std::to_string(expected_cells) + " (as many as the header on line " +
                           std::to_string(header_line.number) + ")");
    }
    const long long id = col_face >= 0 ? integer(line, cells[col_face], "face_id", 0) : 0;
    ++rows_per_face[id];
    if (face < 0) face = id;
    if (id != face) continue;
    const long long frame = integer(line, cells[0], "frame", 1);
    if (!frames.empty() && frame - 1 <= frames.back()) {
      throw InputError(file, line.number, cells[0].column,
                       "frame " + std::to_string(frame) + " of face " + std::to_string(face) +
                           " is not after frame " + std::to_string(frames.back() + 1) +
                           " on line " + std::to_string(row_lines.back()) +
                           ", expected increasing frames");
    }
    const double t = number(line, cells[col_time], "timestamp");
    if (std::abs(t) > 1e10) {
      throw InputError(
          file, line.number, cells[col_time].column,
          "timestamp " + quote(cells[col_time].text) + " is out of range, expected seconds");
    }
    const double confidence = number(line, cells[col_conf], "confidence");
    const double success = number(line, cells[col_success], "success");
    if (success != 0 && success != 1) {
      throw InputError(file, line.number, cells[col_success].column,
                       "success is " + quote(cells[col_success].text) + ", expected 0 or 1");
    }
    const bool valid = success == 1 && confidence >= options.min_confidence;
    if (success != 1) {
      ++failed;
    } else if (!valid) {
      ++low_confidence;
    }
    if (valid) {
      for (int j = 0; j < c; ++j) {
        row_values.push_back(number(line, cells[kept[j]], "column " + quote(header[kept[j]].text)));
      }
      for (int p : presence) {
        const double v = number(line, cells[p], "column " + quote(header[p].text));
        if (v != 0 && v != 1) {
          throw InputError(file, line.number, cells[p].column,
                           "column " + quote(header[p].text) + " holds " + quote(cells[p].text) +
                               ", expected 0 or 1 (an action unit's presence)");
        }
      }
    } else {
      row_values.insert(row_values.end(), c, 0.0);
    }
    seq.valid.push_back(valid ? 1 : 0);
    frames.push_back(frame - 1);
    times.push_back(t);
    row_lines.push_back(line.number);
  }
  if (rows_per_face.empty()) {
    throw InputError(file, header_line.number, 0,
                     "no data rows after the header, expected at least one frame");
  }
  std::string faces;
  for (const auto& [id, count] : rows_per_face) {
    faces +=
        (faces.empty() ? "" : ", ") + std::to_string(id) + " (" + std::to_string(count) + " rows)";
  }
  if (frames.empty()) {
    throw InputError(file, 0, 0,
                     "no rows of face " + std::to_string(face) + "; the file has face_id " + faces);
  }
  const int n = static_cast<int>(frames.size());
  seq.values =
      Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
          row_values.data(), n, c);
  seq.frames = frames;

  // Rate: the mean time per frame from the first row to the last. OpenFace rounds timestamps to
  // milliseconds, so consecutive spacings jitter (0.033, 0.034 at 30 fps); the mean does not.
  bool increasing = true;
  for (int r = 1; r < n; ++r) increasing = increasing && times[r] > times[r - 1];
  if (increasing && n > 1) {
    std::string note;
    const double spacing =
        (times[n - 1] - times[0]) / static_cast<double>(frames[n - 1] - frames[0]);
    const double inferred = fps_from_spacing(spacing, "timestamps: mean spacing", &note);
    seq.fps = options.fps > 0 ? options.fps : inferred;
    if (options.fps > 0) note += "; overridden: " + detail::format_double(options.fps) + " fps";
    seq.notes.push_back(note);
  } else {
    seq.fps = options.fps > 0 ? options.fps : 30.0;
    seq.notes.push_back(std::string(n > 1 ? "timestamps do not increase" : "one frame") +
                        ": frame rate " + detail::format_double(seq.fps) + " fps" +
                        (options.fps > 0 ? " (--fps)" : " assumed (--fps)"));
  }
  if (rows_per_face.size() > 1) {
    seq.notes.push_back("several faces: face_id " + faces + "; read face " + std::to_string(face) +
                        " (--face)");
  }
  seq.notes.push_back(std::to_string(failed) + " row(s) with success 0 and " +
                      std::to_string(low_confidence) + " with confidence below " +
                      detail::format_double(options.min_confidence) +
                      " kept as invalid frames (--min-confidence)");
  seq.notes.push_back("channels: " + std::to_string(aus) +
                      " AU intensities (AUxx_r, named AUxx) and " + std::to_string(c - aus) +
                      " gaze / head angles; left out: " + std::to_string(presence.size()) +
                      " AU presence and " + std::to_string(skipped) +
                      " other columns (landmarks, gaze vectors, head "
                      "translation, shape parameters)");
  return seq;
}

}  // namespace retarget
