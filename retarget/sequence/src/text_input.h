#pragma once
// Private to retarget/src: reading a whole text file with the errors users need (missing file,
// directory given as a file, unreadable), splitting it into numbered lines and comma-separated
// cells that remember their 1-based column, and parsing numbers strictly.

#include <string>
#include <string_view>
#include <vector>

namespace retarget::detail {

// The whole content of `path`. Throws InputError(path, 0, 0, ...) when it does not exist, is a
// directory, or cannot be read.
std::string read_text_file(const std::string& path);

struct Line {
  std::string_view text;  // without the line terminator (\n or \r\n)
  int number = 0;         // 1-based
};
// Splits on \n, strips a trailing \r; the last line is kept only when it is not empty.
std::vector<Line> split_lines(std::string_view text);

// Index of the first line that is not blank: a CSV's header. Throws InputError(file, 0, 0, "file
// is empty, expected a header row") when there is none.
size_t header_line_index(const std::vector<Line>& lines, const std::string& file);

struct Cell {
  std::string_view text;  // trimmed of spaces and tabs (and of one pair of double quotes)
  int column = 0;         // 1-based character column where the cell starts
};
std::vector<Cell> split_cells(const Line& line, char separator = ',');
// The same into `cells` (cleared first), which keeps its storage from line to line.
void split_cells(const Line& line, std::vector<Cell>& cells, char separator = ',');

bool is_blank(std::string_view s);

// Parses the whole of `s` as a decimal floating-point number (no NaN, no infinity, no trailing
// characters). Returns false when it is not one; `out` is then unspecified. `nan_or_inf` is set
// when the text spells NaN or infinity (so that the caller can say so).
bool parse_double(std::string_view s, double& out, bool& nan_or_inf);
// Parses the whole of `s` as a decimal integer.
bool parse_int64(std::string_view s, long long& out);

// Shortest decimal text that reads back to exactly `v` (std::to_chars); `v` must be finite.
std::string format_double(double v);
// The same text appended to `out`.
void append_double(std::string& out, double v);

// The most channels a sequence may hold (a hostile header is refused before anything is sized by
// it); 61 for a Live Link Face take, a few hundred for large rigs.
constexpr size_t kMaxChannels = 4096;

// "'abc'" with the text cut to 40 characters, for messages.
std::string quote(std::string_view s);

}  // namespace retarget::detail
