#include "sequence/livelinkface.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>

#include "sequence/error.h"
#include "text_input.h"

namespace retarget {

using detail::Cell;
using detail::Line;
using detail::quote;

namespace {

constexpr double kTimecodeFrameRate = 60.0;  // FF counts 0..59

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(a[i])) !=
        std::tolower(static_cast<unsigned char>(b[i])))
      return false;
  }
  return true;
}

bool is_header_cells(const std::vector<Cell>& cells) {
  return cells.size() >= 2 && iequals(cells[0].text, "Timecode") &&
         iequals(cells[1].text, "BlendShapeCount");
}

bool parse_uint(std::string_view s, int& out) {
  if (s.empty() || s.size() > 3) return false;
  out = 0;
  for (char c : s) {
    if (c < '0' || c > '9') return false;
    out = out * 10 + (c - '0');
  }
  return true;
}

}  // namespace

bool is_livelinkface_header(const std::string& first_line) {
  Line line{first_line, 1};
  return is_header_cells(detail::split_cells(line));
}

bool parse_livelinkface_timecode(const std::string& text, double& seconds) {
  // HH:MM:SS:FF[.fff]
  std::string_view t = text;
  int parts[3];
  for (int& p : parts) {
    const size_t colon = t.find(':');
    if (colon == std::string_view::npos || !parse_uint(t.substr(0, colon), p)) return false;
    t.remove_prefix(colon + 1);
  }
  double ff;
  bool special;
  if (t.empty() || t.front() == '-' || t.front() == '+' || !detail::parse_double(t, ff, special))
    return false;
  if (parts[0] > 23 || parts[1] > 59 || parts[2] > 59 || ff < 0 || ff >= kTimecodeFrameRate)
    return false;
  seconds = parts[0] * 3600.0 + parts[1] * 60.0 + parts[2] + ff / kTimecodeFrameRate;
  return true;
}

std::string format_livelinkface_timecode(double seconds) {
  seconds = std::fmod(std::max(seconds, 0.0), 86400.0);
  const int h = static_cast<int>(seconds / 3600);
  const int m = static_cast<int>((seconds - h * 3600) / 60);
  const int s = static_cast<int>(seconds - h * 3600 - m * 60);
  double ff = (seconds - h * 3600 - m * 60 - s) * kTimecodeFrameRate;
  if (ff >= 59.9995) ff = 59.999;
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%02d:%02d:%02d:%06.3f", h, m, s, ff);
  return buf;
}

double infer_fps(const std::vector<double>& timecodes, std::string* note,
                 const std::string& source) {
  std::vector<double> d;
  for (size_t i = 1; i < timecodes.size(); ++i) d.push_back(timecodes[i] - timecodes[i - 1]);
  if (d.empty()) {
    if (note) *note = "one frame: no spacing to measure, 30 fps assumed";
    return 30.0;
  }
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  double median = d[d.size() / 2];
  if (d.size() % 2 == 0) {
    const double lower = *std::max_element(d.begin(), d.begin() + d.size() / 2);
    median = 0.5 * (median + lower);
  }
  return fps_from_spacing(median, source + ": median spacing", note);
}

double fps_from_spacing(double spacing, const std::string& how, std::string* note) {
  char buf[240];
  if (!(spacing > 0) || !std::isfinite(1.0 / spacing)) {
    std::snprintf(buf, sizeof(buf), "frame rate inferred from %s %g s: not a rate, 30 fps assumed",
                  how.c_str(), spacing);
    if (note) *note = buf;
    return 30.0;
  }
  const double measured = 1.0 / spacing;
  static const double kStandard[] = {23.976, 24, 25, 29.97, 30, 48, 50, 59.94, 60, 90, 120, 240};
  double best = 0, best_err = 1e300;
  for (double r : kStandard) {
    const double err = std::abs(measured - r) / r;
    if (err < best_err) {
      best_err = err;
      best = r;
    }
  }
  if (best_err <= 0.01) {
    std::snprintf(buf, sizeof(buf),
                  "frame rate inferred from %s %.6f s = %.4f fps, rounded to %g fps", how.c_str(),
                  spacing, measured, best);
    if (note) *note = buf;
    return best;
  }
  std::snprintf(buf, sizeof(buf),
                "frame rate inferred from %s %.6f s = %.4f fps (no standard rate within 1%%)",
                how.c_str(), spacing, measured);
  if (note) *note = buf;
  return measured;
}

int64_t assign_frames_from_times(Sequence& seq, const std::vector<double>& times,
                                 double fps_override, const std::string& source) {
  std::string note;
  const double inferred = infer_fps(times, &note, source);
  if (fps_override > 0) {
    seq.fps = fps_override;
    seq.notes.push_back(note + "; overridden: " + detail::format_double(fps_override) + " fps");
  } else {
    seq.fps = inferred;
    seq.notes.push_back(note);
  }
  const size_t n = times.size();
  seq.frames.assign(n, 0);
  int64_t gaps = 0;
  for (size_t r = 1; r < n; ++r) {
    const double steps = std::round((times[r] - times[r - 1]) * seq.fps);
    // At least one frame on; a step beyond 1e12 frames (absurd stamps) is cut there.
    const int64_t step = static_cast<int64_t>(std::clamp(steps, 1.0, 1e12));
    gaps += step - 1;
    seq.frames[r] = seq.frames[r - 1] + step;
  }
  return gaps;
}

Sequence parse_livelinkface(const std::string& text, const std::string& file,
                            const ReadOptions& options) {
  const std::vector<Line> lines = detail::split_lines(text);
  const size_t first = detail::header_line_index(lines, file);
  const Line& header_line = lines[first];
  const std::vector<Cell> header = detail::split_cells(header_line);
  if (!is_header_cells(header)) {
    throw InputError(file, header_line.number, 1,
                     "not a Live Link Face header: expected 'Timecode,BlendShapeCount,...'");
  }
  Sequence seq;
  seq.format = "livelinkface";
  if (header.size() - 2 > detail::kMaxChannels) {
    throw InputError(file, header_line.number, 0,
                     "the header names " + std::to_string(header.size() - 2) +
                         " channels, more than the " + std::to_string(detail::kMaxChannels) +
                         " a sequence may hold");
  }
  for (size_t i = 2; i < header.size(); ++i) {
    if (header[i].text.empty()) {
      throw InputError(file, header_line.number, header[i].column,
                       "empty channel name in header column " + std::to_string(i + 1));
    }
    const std::string name(header[i].text);
    if (std::find(seq.channels.begin(), seq.channels.end(), name) != seq.channels.end()) {
      throw InputError(file, header_line.number, header[i].column,
                       "duplicate channel name " + quote(name));
    }
    seq.channels.push_back(name);
  }
  const int c = static_cast<int>(seq.channels.size());
  if (c == 0) {
    throw InputError(file, header_line.number, 0, "the header names no channels after the count");
  }

  std::vector<double> row_values;
  std::vector<uint8_t> valid;
  std::vector<double> times;
  std::vector<int> row_lines;
  double day_offset = 0;
  for (size_t li = first + 1; li < lines.size(); ++li) {
    const Line& line = lines[li];
    if (detail::is_blank(line.text)) continue;
    std::vector<Cell> cells = detail::split_cells(line);
    // Trailing empty cells (a trailing comma) are not values.
    while (cells.size() > 2 && cells.back().text.empty()) cells.pop_back();
    double t;
    if (!parse_livelinkface_timecode(std::string(cells[0].text), t)) {
      throw InputError(
          file, line.number, cells[0].column,
          "timecode " + quote(cells[0].text) + " is not HH:MM:SS:FF.fff (FF.fff below 60)");
    }
    t += day_offset;
    if (!times.empty() && t < times.back() - 43200.0) {
      day_offset += 86400.0;
      t += 86400.0;
    }
    if (!times.empty() && t <= times.back()) {
      throw InputError(file, line.number, cells[0].column,
                       "timecode " + quote(cells[0].text) +
                           " is not later than the previous row's " +
                           quote(format_livelinkface_timecode(times.back())) +
                           ", expected increasing timecodes");
    }
    if (cells.size() < 2) {
      throw InputError(file, line.number, static_cast<int>(line.text.size()) + 1,
                       "row ends after the timecode, expected the BlendShapeCount cell");
    }
    long long count;
    if (!detail::parse_int64(cells[1].text, count) || count < 0) {
      throw InputError(
          file, line.number, cells[1].column,
          "BlendShapeCount " + quote(cells[1].text) + " is not a non-negative integer");
    }
    const int values_here = static_cast<int>(cells.size()) - 2;
    if (count == 0 && values_here == 0) {
      // Tracking lost: keep the frame, mark it.
      row_values.insert(row_values.end(), c, 0.0);
      valid.push_back(0);
    } else {
      if (values_here != c) {
        const int column =
            values_here > c ? cells[2 + c].column : static_cast<int>(line.text.size()) + 1;
        throw InputError(file, line.number, column,
                         "found " + std::to_string(values_here) + " values, expected " +
                             std::to_string(c) + " (one per channel in the header)");
      }
      if (count != c) {
        throw InputError(file, line.number, cells[1].column,
                         "BlendShapeCount is " + std::to_string(count) + " but the row holds " +
                             std::to_string(values_here) + " values");
      }
      for (int j = 0; j < c; ++j) {
        const Cell& cell = cells[2 + j];
        double v;
        bool special;
        if (!detail::parse_double(cell.text, v, special)) {
          throw InputError(
              file, line.number, cell.column,
              "channel " + quote(seq.channels[j]) + ": found " +
                  (cell.text.empty() ? std::string("an empty cell")
                                     : quote(cell.text) + (special ? " (not finite)" : "")) +
                  ", expected a finite number");
        }
        row_values.push_back(v);
      }
      valid.push_back(1);
    }
    times.push_back(t);
    row_lines.push_back(line.number);
  }
  const int n = static_cast<int>(times.size());
  if (n == 0) {
    throw InputError(file, header_line.number, 0,
                     "no data rows after the header, expected at least one frame");
  }
  seq.values =
      Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
          row_values.data(), n, c);
  seq.valid = std::move(valid);
  seq.timecodes = times;
  const int64_t gaps = assign_frames_from_times(seq, times, options.fps, "timecodes");
  const int lost = n - seq.num_valid();
  seq.notes.push_back("frame indices from timecodes: " + std::to_string(gaps) +
                      " dropped frame(s) left as gaps; " + std::to_string(lost) +
                      " row(s) with tracking lost kept as invalid frames");
  // MediaPipe Face Landmarker blendshapes written in this layout carry its `_neutral` category,
  // a score of the neutral face rather than a shape.
  if (const int neutral = seq.channel_index("_neutral"); neutral >= 0 && c > 1) {
    const int right = c - neutral - 1;
    seq.values.middleCols(neutral, right) = seq.values.rightCols(right).eval();
    seq.values.conservativeResize(Eigen::NoChange, c - 1);
    seq.channels.erase(seq.channels.begin() + neutral);
    seq.notes.push_back("column '_neutral' (MediaPipe's neutral-face score) left out");
  }
  return seq;
}

Sequence read_livelinkface(const std::string& path, const ReadOptions& options) {
  return parse_livelinkface(detail::read_text_file(path), path, options);
}

}  // namespace retarget
