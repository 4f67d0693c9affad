#include "sequence/csv.h"

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <ostream>
#include <string>
#include <string_view>
#include <unordered_map>

#include "sequence/error.h"
#include "text_input.h"

namespace retarget {

using detail::Cell;
using detail::Line;
using detail::quote;

Sequence parse_csv(const std::string& text, const std::string& file, const ReadOptions& options) {
  const std::vector<Line> lines = detail::split_lines(text);
  size_t first = 0;
  while (first < lines.size() && detail::is_blank(lines[first].text)) ++first;
  if (first == lines.size()) {
    throw InputError(file, 0, 0,
                     text.empty() ? "file is empty, expected a header row of channel names"
                                  : "file holds only blank lines, expected a header row");
  }
  const Line& header_line = lines[first];
  const std::vector<Cell> header = detail::split_cells(header_line);

  // A header is names: a first row that is all numbers means the header is missing.
  bool all_numbers = true;
  for (const Cell& c : header) {
    double v;
    bool special;
    if (!detail::parse_double(c.text, v, special)) all_numbers = false;
  }
  if (all_numbers) {
    throw InputError(file, header_line.number, 1,
                     "found a row of numbers where the header row was expected: the first line "
                     "must name the channels (e.g. frame,jawOpen,...)");
  }

  const bool has_frame = header.front().text == "frame";
  int valid_col = -1;
  std::vector<int> channel_cols;
  Sequence seq;
  seq.format = "csv";
  std::unordered_map<std::string, int> seen;
  for (size_t i = has_frame ? 1 : 0; i < header.size(); ++i) {
    const Cell& c = header[i];
    const std::string name(c.text);
    if (name.empty()) {
      throw InputError(
          file, header_line.number, c.column,
          "empty channel name in header column " + std::to_string(i + 1) + ", expected a name");
    }
    if (name == "frame") {
      throw InputError(
          file, header_line.number, c.column,
          "'frame' may only be the first column (found in column " + std::to_string(i + 1) + ")");
    }
    if (name == "valid" && valid_col < 0) {
      valid_col = static_cast<int>(i);
      continue;
    }
    auto [it, inserted] = seen.emplace(name, static_cast<int>(i));
    if (!inserted) {
      throw InputError(file, header_line.number, c.column,
                       "duplicate channel name " + quote(name) + " (also column " +
                           std::to_string(it->second + 1) + "), expected unique names");
    }
    channel_cols.push_back(static_cast<int>(i));
    seq.channels.push_back(name);
  }

  if (seq.channels.size() > detail::kMaxChannels) {
    throw InputError(file, header_line.number, 0,
                     "the header names " + std::to_string(seq.channels.size()) +
                         " channels, more than the " + std::to_string(detail::kMaxChannels) +
                         " a sequence may hold");
  }
  if (seq.channels.empty()) {
    throw InputError(file, header_line.number, 0,
                     "the header names no channels, expected at least one column of values");
  }

  // Rows: first every row's cell count (a row of the wrong width is reported before a bad value
  // on an earlier row), then the values, each row split into the same vector of cells.
  const size_t expected_cells = header.size();
  std::vector<size_t> row_lines;  // indices into `lines`
  row_lines.reserve(lines.size() - first);
  for (size_t li = first + 1; li < lines.size(); ++li) {
    const std::string_view row = lines[li].text;
    if (detail::is_blank(row)) continue;
    if (static_cast<size_t>(std::count(row.begin(), row.end(), ',')) + 1 != expected_cells) {
      const std::vector<Cell> cells = detail::split_cells(lines[li]);
      const int column = cells.size() > expected_cells ? cells[expected_cells].column
                                                       : static_cast<int>(row.size()) + 1;
      throw InputError(file, lines[li].number, column,
                       "found " + std::to_string(cells.size()) + " cells, expected " +
                           std::to_string(expected_cells) + " (as many as the header on line " +
                           std::to_string(header_line.number) + ")");
    }
    row_lines.push_back(li);
  }
  if (row_lines.empty()) {
    throw InputError(file, header_line.number, 0,
                     "no data rows after the header, expected at least one frame");
  }

  const int n = static_cast<int>(row_lines.size());
  const int c = static_cast<int>(seq.channels.size());
  seq.values.resize(n, c);
  seq.frames.resize(n);
  seq.valid.assign(n, 1);
  std::unordered_map<int64_t, int> frame_line;
  if (has_frame) frame_line.reserve(static_cast<size_t>(n));
  std::vector<Cell> cells;
  cells.reserve(expected_cells);
  for (int r = 0; r < n; ++r) {
    detail::split_cells(lines[row_lines[r]], cells);
    const int line = lines[row_lines[r]].number;
    if (has_frame) {
      long long f;
      if (!detail::parse_int64(cells[0].text, f)) {
        throw InputError(file, line, cells[0].column,
                         "frame index " + quote(cells[0].text) +
                             " is not an integer, expected a 0-based integer frame index");
      }
      if (f < 0) {
        throw InputError(file, line, cells[0].column,
                         "frame index " + std::to_string(f) + " is negative, expected >= 0");
      }
      auto [it, inserted] = frame_line.emplace(f, line);
      if (!inserted) {
        throw InputError(file, line, cells[0].column,
                         "duplicate frame index " + std::to_string(f) + " (also on line " +
                             std::to_string(it->second) + "), expected each frame once");
      }
      if (!options.any_frame_order && r > 0 && f <= seq.frames[r - 1]) {
        throw InputError(file, line, cells[0].column,
                         "frame index " + std::to_string(f) + " is not greater than " +
                             std::to_string(seq.frames[r - 1]) +
                             " on the previous row, expected strictly increasing frames");
      }
      seq.frames[r] = f;
    } else {
      seq.frames[r] = r;
    }
    if (valid_col >= 0) {
      const Cell& cell = cells[valid_col];
      if (cell.text == "1") {
        seq.valid[r] = 1;
      } else if (cell.text == "0") {
        seq.valid[r] = 0;
      } else {
        throw InputError(file, line, cell.column,
                         "column 'valid' holds " + quote(cell.text) + ", expected 0 or 1");
      }
    }
    for (int j = 0; j < c; ++j) {
      const Cell& cell = cells[channel_cols[j]];
      double v;
      bool special;
      if (!detail::parse_double(cell.text, v, special)) {
        std::string what = cell.text.empty() ? std::string("an empty cell")
                           : special         ? quote(cell.text) + " (not finite)"
                                             : quote(cell.text);
        throw InputError(
            file, line, cell.column,
            "channel " + quote(seq.channels[j]) + ": found " + what + ", expected a finite number");
      }
      seq.values(r, j) = v;
    }
  }
  seq.fps = options.fps > 0 ? options.fps : 30.0;
  if (options.fps <= 0) seq.notes.push_back("frame rate not in the file: 30 fps assumed (--fps)");
  if (options.any_frame_order) sort_by_frame(seq);
  return seq;
}

Sequence read_csv(const std::string& path, const ReadOptions& options) {
  return parse_csv(detail::read_text_file(path), path, options);
}

void write_csv(const Sequence& seq, std::ostream& out) {
  const bool write_valid = seq.num_valid() != seq.num_frames();
  std::string row = "frame";
  for (const std::string& name : seq.channels) row += ',' + name;
  if (write_valid) row += ",valid";
  row += '\n';
  out << row;
  // A row at a time into one string, the numbers by std::to_chars: no stream formatting per cell.
  for (int r = 0; r < seq.num_frames(); ++r) {
    row.clear();
    char frame[24];
    const int64_t f = seq.frames.empty() ? static_cast<int64_t>(r) : seq.frames[r];
    row.append(frame, std::to_chars(frame, frame + sizeof frame, f).ptr);
    for (int j = 0; j < seq.num_channels(); ++j) {
      row += ',';
      detail::append_double(row, seq.values(r, j));
    }
    if (write_valid) row += seq.is_valid(r) ? ",1" : ",0";
    row += '\n';
    out << row;
  }
}

}  // namespace retarget
