#include "text_input.h"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <system_error>

#include "sequence/error.h"

namespace retarget::detail {

namespace fs = std::filesystem;

std::string read_text_file(const std::string& path) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (path.empty()) throw InputError("", 0, 0, "no file name given");
  if (!fs::exists(st)) throw InputError(path, 0, 0, "file does not exist");
  if (fs::is_directory(st)) throw InputError(path, 0, 0, "is a directory, expected a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, 0, "cannot open the file for reading");
  // Straight into the string, in one read where the size is known (a regular file; one byte more
  // to meet its end), in blocks otherwise (a pipe) or when it grows meanwhile.
  std::string text;
  size_t block = size_t{1} << 16;
  if (fs::is_regular_file(st)) {
    const uintmax_t size = fs::file_size(path, ec);
    if (!ec) block = static_cast<size_t>(size) + 1;
  }
  while (in) {
    const size_t had = text.size();
    text.resize(had + block);
    in.read(&text[had], static_cast<std::streamsize>(block));
    text.resize(had + static_cast<size_t>(in.gcount()));
    block = size_t{1} << 16;
  }
  if (in.bad()) throw InputError(path, 0, 0, "reading the file failed");
  return text;
}

std::vector<Line> split_lines(std::string_view text) {
  std::vector<Line> lines;
  size_t start = 0;
  int number = 1;
  while (start < text.size()) {
    size_t end = text.find('\n', start);
    const bool last = end == std::string_view::npos;
    if (last) end = text.size();
    std::string_view s = text.substr(start, end - start);
    if (!s.empty() && s.back() == '\r') s.remove_suffix(1);
    lines.push_back({s, number});
    ++number;
    start = end + 1;
  }
  return lines;
}

size_t header_line_index(const std::vector<Line>& lines, const std::string& file) {
  size_t first = 0;
  while (first < lines.size() && is_blank(lines[first].text)) ++first;
  if (first == lines.size()) throw InputError(file, 0, 0, "file is empty, expected a header row");
  return first;
}

static std::string_view trim(std::string_view s, size_t& offset) {
  offset = 0;
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) {
    s.remove_prefix(1);
    ++offset;
  }
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

void split_cells(const Line& line, std::vector<Cell>& cells, char separator) {
  cells.clear();
  size_t start = 0;
  const std::string_view t = line.text;
  while (true) {
    size_t end = t.find(separator, start);
    if (end == std::string_view::npos) end = t.size();
    size_t offset = 0;
    std::string_view cell = trim(t.substr(start, end - start), offset);
    if (cell.size() >= 2 && cell.front() == '"' && cell.back() == '"') {
      cell = cell.substr(1, cell.size() - 2);
      ++offset;
    }
    cells.push_back({cell, static_cast<int>(start + offset) + 1});
    if (end == t.size()) break;
    start = end + 1;
  }
}

std::vector<Cell> split_cells(const Line& line, char separator) {
  std::vector<Cell> cells;
  split_cells(line, cells, separator);
  return cells;
}

bool is_blank(std::string_view s) {
  for (char c : s) {
    if (c != ' ' && c != '\t' && c != '\r') return false;
  }
  return true;
}

static bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    char x = a[i], y = b[i];
    if (x >= 'A' && x <= 'Z') x = static_cast<char>(x - 'A' + 'a');
    if (y >= 'A' && y <= 'Z') y = static_cast<char>(y - 'A' + 'a');
    if (x != y) return false;
  }
  return true;
}

bool parse_double(std::string_view s, double& out, bool& nan_or_inf) {
  nan_or_inf = false;
  const char* first = s.data();
  const char* last = s.data() + s.size();
  if (first != last && *first == '+') ++first;  // from_chars does not take a leading '+'
  // The common case first: a finite number and nothing after it. NaN and infinity, which
  // from_chars reads too, are told apart below.
  const auto [ptr, ec] = std::from_chars(first, last, out, std::chars_format::general);
  if (first != last && ec == std::errc() && ptr == last && std::isfinite(out)) return true;

  std::string_view body = s;
  if (!body.empty() && (body.front() == '+' || body.front() == '-')) body.remove_prefix(1);
  if (iequals(body, "nan") || iequals(body, "inf") || iequals(body, "infinity") ||
      iequals(body, "1.#INF") || iequals(body, "1.#QNAN") || iequals(body, "-nan(ind)")) {
    nan_or_inf = true;
    return false;
  }
  if (first == last) return false;
  if (ec == std::errc::result_out_of_range) {
    nan_or_inf = true;  // a literal too large for a double is an infinity in practice
    return false;
  }
  if (ec != std::errc() || ptr != last) return false;
  nan_or_inf = true;  // parsed, not finite ("nan(...)", say)
  return false;
}

bool parse_int64(std::string_view s, long long& out) {
  if (s.empty()) return false;
  const char* first = s.data();
  const char* last = s.data() + s.size();
  if (*first == '+') ++first;
  if (first == last) return false;
  const auto [ptr, ec] = std::from_chars(first, last, out);
  return ec == std::errc() && ptr == last;
}

void append_double(std::string& out, double v) {
  char buf[64];
  if (v == 0.0) v = 0.0;  // no "-0"
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof(buf), v);
  (void)ec;
  out.append(buf, ptr);
}

std::string format_double(double v) {
  std::string text;
  append_double(text, v);
  return text;
}

std::string quote(std::string_view s) {
  if (s.size() > 40) return "'" + std::string(s.substr(0, 40)) + "...'";
  return "'" + std::string(s) + "'";
}

}  // namespace retarget::detail
