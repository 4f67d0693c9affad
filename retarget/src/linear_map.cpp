// Reading and binding linear per-output maps (retarget/linear_map.h). Writing them and the
// learnt map of a model live in map_export.cpp.
#include "retarget/linear_map.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "sequence/channel_names.h"
#include "sequence/error.h"

namespace retarget {
namespace {

std::string trim(const std::string& s) {
  size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return s.substr(a, b - a);
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool has_space(const std::string& s) {
  for (char c : s) {
    if (std::isspace(static_cast<unsigned char>(c))) return true;
  }
  return false;
}

// The lines of `text` without their line ends ("\n", "\r\n").
std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::string line;
  std::istringstream in(text);
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(line);
  }
  return lines;
}

// 1-based column of `part` within `line` (its first occurrence at or after `from`).
int column_of(const std::string& line, const std::string& part, size_t from = 0) {
  const size_t at = part.empty() ? std::string::npos : line.find(part, from);
  return at == std::string::npos ? 0 : static_cast<int>(at) + 1;
}

enum class Reserved { kNone, kOffset, kMin, kMax };

Reserved reserved_of(const std::string& name) {
  if (name == "(offset)") return Reserved::kOffset;
  if (name == "(min)") return Reserved::kMin;
  if (name == "(max)") return Reserved::kMax;
  return Reserved::kNone;
}

// Collects terms and reserved values into a LinearMap, in the order controls first appear, and
// refuses what both formats refuse (a control twice for one source, a value twice, min > max).
class Builder {
 public:
  explicit Builder(std::string file) { map_.file = std::move(file); }

  LinearMap& map() { return map_; }

  // `block`: the source curve (or reserved name) and the line that opened its block.
  void add(const std::string& block, int block_line, const std::string& control, double value,
           int line, int column) {
    const Reserved r = reserved_of(block);
    MapOutput& out = output(control, line);
    const std::string key = block + "\n" + control;
    const auto seen = seen_.find(key);
    if (seen != seen_.end()) {
      throw InputError(map_.file, line, column,
                       "the control '" + control + "' is named twice in the block '" + block +
                           "' (line " + std::to_string(block_line) + "; first at line " +
                           std::to_string(seen->second) +
                           "), expected each control once per block");
    }
    seen_.emplace(key, line);
    switch (r) {
      case Reserved::kNone:
        out.terms.push_back({block, value, line});
        break;
      case Reserved::kOffset:
        out.offset = value;
        break;
      case Reserved::kMin:
        out.lower = value;
        break;
      case Reserved::kMax:
        out.upper = value;
        break;
    }
    if (out.lower > out.upper) {
      throw InputError(map_.file, line, column,
                       "the control '" + control + "' has (min) above (max), expected min <= max");
    }
  }

  LinearMap finish(int lines) {
    size_t terms = 0;
    for (const MapOutput& o : map_.outputs) terms += o.terms.size();
    if (terms == 0) {
      throw InputError(map_.file, lines > 0 ? lines : 0, 0,
                       "the map has no terms, expected at least one source curve with "
                       "'control = weight' lines");
    }
    return std::move(map_);
  }

 private:
  MapOutput& output(const std::string& control, int line) {
    const auto it = index_.find(control);
    if (it != index_.end()) return map_.outputs[it->second];
    index_.emplace(control, map_.outputs.size());
    MapOutput out;
    out.control = control;
    out.line = line;
    map_.outputs.push_back(out);
    return map_.outputs.back();
  }

  LinearMap map_;
  std::map<std::string, size_t> index_;
  std::map<std::string, int> seen_;  // block + control -> line
};

// A weight or reserved value: all of `text` a finite number.
double number_at(const std::string& file, int line, int column, const std::string& text,
                 const std::string& what) {
  if (text.empty()) {
    throw InputError(file, line, column, "found no " + what + ", expected a number");
  }
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size()) {
    throw InputError(file, line, column,
                     "found '" + text + "' as the " + what + ", expected a number");
  }
  if (!std::isfinite(v) || errno == ERANGE) {
    throw InputError(file, line, column,
                     "found '" + text + "' as the " + what + ", expected a finite number");
  }
  return v;
}

const char* const kReservedHint = "(offset), (min) or (max)";

void check_block_name(const std::string& file, int line, const std::string& raw,
                      const std::string& name) {
  if (has_space(name)) {
    throw InputError(
        file, line, column_of(raw, name),
        "found '" + name + "', expected a source curve name (one word) or 'control = weight'");
  }
  if (name.front() == '(' && reserved_of(name) == Reserved::kNone) {
    throw InputError(file, line, column_of(raw, name),
                     "found the reserved block '" + name + "', expected " + kReservedHint);
  }
}

LinearMap parse_text(const std::string& text, const std::string& file) {
  const std::vector<std::string> lines = split_lines(text);
  Builder b(file);
  std::string block;  // the current block's source curve ("" before the first)
  int block_line = 0;
  int block_terms = 0;
  bool first = true;                  // no line with content read yet
  std::map<std::string, int> blocks;  // source curve -> the line of its block
  auto close_block = [&]() {
    if (!block.empty() && block_terms == 0 && reserved_of(block) == Reserved::kNone) {
      throw InputError(file, block_line, 1,
                       "the curve '" + block +
                           "' has no 'control = weight' lines, expected at least one after it");
    }
    block.clear();
    block_terms = 0;
  };
  for (size_t i = 0; i < lines.size(); ++i) {
    const int number = static_cast<int>(i) + 1;
    const std::string& raw = lines[i];
    const std::string line = trim(raw);
    if (line.empty()) {
      close_block();
      continue;
    }
    if (line[0] == '#') continue;  // a comment
    const size_t eq = line.find('=');
    if (eq == std::string::npos) {
      // A source curve, a reserved block, or (first, and not followed by terms) the pose's name.
      const bool next_is_term = i + 1 < lines.size() &&
                                trim(lines[i + 1]).find('=') != std::string::npos &&
                                trim(lines[i + 1])[0] != '#';
      if (first && !next_is_term) {
        b.map().pose = line;
        first = false;
        continue;
      }
      first = false;
      close_block();
      check_block_name(file, number, raw, line);
      const auto again = blocks.find(line);
      if (again != blocks.end()) {
        throw InputError(file, number, column_of(raw, line),
                         "the block '" + line + "' appears again (first at line " +
                             std::to_string(again->second) + "), expected each block once");
      }
      blocks.emplace(line, number);
      block = line;
      block_line = number;
      continue;
    }
    first = false;
    const std::string control = trim(line.substr(0, eq));
    const std::string value = trim(line.substr(eq + 1));
    const size_t eq_in_raw = raw.find('=');
    if (block.empty()) {
      throw InputError(file, number, 1,
                       "found 'control = weight' outside a block, expected a source curve name "
                       "(or " +
                           std::string(kReservedHint) + ") on the line before");
    }
    if (control.empty() || has_space(control)) {
      throw InputError(file, number, control.empty() ? 1 : column_of(raw, control),
                       "found '" + line + "', expected 'control = weight' (one control name)");
    }
    const int value_column =
        value.empty() ? static_cast<int>(eq_in_raw) + 2 : column_of(raw, value, eq_in_raw + 1);
    const double v = number_at(file, number, value_column, value,
                               reserved_of(block) == Reserved::kNone ? "weight" : "value");
    b.add(block, block_line, control, v, number, column_of(raw, control));
    ++block_terms;
  }
  close_block();
  return b.finish(static_cast<int>(lines.size()));
}

// Splits a csv line at commas (fields may be quoted with "..."; "" inside quotes is a quote).
// columns[k]: the 1-based column where field k starts.
std::vector<std::string> csv_fields(const std::string& line, std::vector<int>& columns) {
  std::vector<std::string> fields;
  columns.clear();
  std::string field;
  bool quoted = false;
  columns.push_back(1);
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.push_back(trim(field));
      field.clear();
      columns.push_back(static_cast<int>(i) + 2);
    } else {
      field += c;
    }
  }
  fields.push_back(trim(field));
  return fields;
}

bool is_csv_header(const std::string& line) {
  std::vector<int> columns;
  const std::vector<std::string> f = csv_fields(line, columns);
  return f.size() == 3 && lower(f[0]) == "source" && lower(f[1]) == "control" &&
         lower(f[2]) == "weight";
}

LinearMap parse_csv(const std::string& text, const std::string& file) {
  const std::vector<std::string> lines = split_lines(text);
  Builder b(file);
  bool header = false;
  std::map<std::string, int> first_line;  // source -> the line it first appears on
  for (size_t i = 0; i < lines.size(); ++i) {
    const int number = static_cast<int>(i) + 1;
    const std::string line = trim(lines[i]);
    if (line.empty() || line[0] == '#') continue;
    if (!header) {
      if (!is_csv_header(line)) {
        throw InputError(file, number, 1,
                         "found '" + line + "', expected the header 'source,control,weight'");
      }
      header = true;
      continue;
    }
    std::vector<int> columns;
    const std::vector<std::string> f = csv_fields(lines[i], columns);
    if (f.size() != 3) {
      throw InputError(
          file, number, 1,
          "found " + std::to_string(f.size()) + " fields, expected 3 (source,control,weight)");
    }
    if (f[0].empty() || (f[0].front() == '(' && reserved_of(f[0]) == Reserved::kNone)) {
      throw InputError(
          file, number, columns[0],
          f[0].empty() ? "found no source, expected a source curve or " + std::string(kReservedHint)
                       : "found the reserved source '" + f[0] + "', expected " + kReservedHint);
    }
    if (f[1].empty()) {
      throw InputError(file, number, columns[1], "found no control, expected a control name");
    }
    const double v = number_at(file, number, columns[2], f[2],
                               reserved_of(f[0]) == Reserved::kNone ? "weight" : "value");
    const int block_line = first_line.emplace(f[0], number).first->second;
    b.add(f[0], block_line, f[1], v, number, columns[1]);
  }
  if (!header) {
    throw InputError(file, 1, 1, "found no header, expected 'source,control,weight'");
  }
  return b.finish(static_cast<int>(lines.size()));
}

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && lower(s.substr(s.size() - suffix.size())) == lower(suffix);
}

std::string joined(const std::vector<std::string>& names, size_t most) {
  std::string s;
  for (size_t i = 0; i < names.size() && i < most; ++i) s += (i ? ", " : "") + names[i];
  if (names.size() > most) s += ", ...";
  return s;
}

}  // namespace

MapFormat parse_map_format(const std::string& name, const std::string& flag) {
  if (name == "txt" || name == "text") return MapFormat::kText;
  if (name == "csv") return MapFormat::kCsv;
  if (name == "maya-py") return MapFormat::kMayaPy;
  if (name == "blender-py") return MapFormat::kBlenderPy;
  throw InputError(flag, 0, 0,
                   "unknown map format '" + name + "', expected text, csv, maya-py or blender-py");
}

MapFormat map_format_for_path(const std::string& path) {
  if (ends_with(path, ".csv")) return MapFormat::kCsv;
  if (ends_with(path, ".py")) {
    throw InputError(path, 0, 0,
                     "a .py map is a Maya or a Blender script, expected --format maya-py or "
                     "--format blender-py");
  }
  return MapFormat::kText;
}

LinearMap parse_linear_map(const std::string& text, const std::string& file, MapFormat format) {
  if (format == MapFormat::kCsv) return parse_csv(text, file);
  if (format == MapFormat::kText) return parse_text(text, file);
  throw InputError(file, 0, 0, "a script map cannot be read, expected a text or csv map");
}

LinearMap read_linear_map(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, 0, "cannot open the map file");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  MapFormat format = map_format_for_path(path);  // throws for a script (.py)
  if (format == MapFormat::kText) {
    // A csv table under another extension: by its header.
    for (const std::string& line : split_lines(text)) {
      const std::string t = trim(line);
      if (t.empty() || t[0] == '#') continue;
      if (is_csv_header(t)) format = MapFormat::kCsv;
      break;
    }
  }
  return parse_linear_map(text, path, format);
}

BoundMap bind_linear_map(const LinearMap& map, const std::vector<std::string>& input_channels,
                         const std::vector<std::string>& output_channels) {
  const long D = static_cast<long>(input_channels.size());
  const long n = static_cast<long>(output_channels.size());
  BoundMap b;
  b.weights = Eigen::MatrixXd::Zero(D, n);
  b.offset = Eigen::RowVectorXd::Zero(n);
  b.lower = Eigen::RowVectorXd::Constant(n, -std::numeric_limits<double>::infinity());
  b.upper = Eigen::RowVectorXd::Constant(n, std::numeric_limits<double>::infinity());
  // Source curves by canonical name, as a track binds to a rig.
  std::vector<std::string> sources;
  std::map<std::string, size_t> source_index;
  for (const MapOutput& o : map.outputs) {
    for (const MapTerm& t : o.terms) {
      if (source_index.emplace(t.source, sources.size()).second) sources.push_back(t.source);
    }
  }
  const ChannelBinding binding = bind_channels(input_channels, sources);
  std::map<std::string, long> output_index;
  for (long j = 0; j < n; ++j) output_index.emplace(output_channels[static_cast<size_t>(j)], j);
  bool any_source = false, any_control = false;
  int first_term_line = 0;
  for (const MapOutput& o : map.outputs) {
    if (first_term_line == 0 && !o.terms.empty()) first_term_line = o.terms.front().line;
    const auto it = output_index.find(o.control);
    if (it == output_index.end()) {
      b.unmatched_controls.push_back(o.control);
      continue;
    }
    any_control = true;
    const long j = it->second;
    b.offset(j) = o.offset;
    b.lower(j) = o.lower;
    b.upper(j) = o.upper;
    for (const MapTerm& t : o.terms) {
      const int c = binding.source_of_target[source_index.at(t.source)];
      if (c < 0) continue;
      any_source = true;
      b.weights(c, j) += t.weight;
    }
  }
  for (size_t k = 0; k < sources.size(); ++k) {
    if (binding.source_of_target[k] < 0) b.unmatched_sources.push_back(sources[k]);
  }
  if (!any_control) {
    const int line = map.outputs.empty() ? 0 : map.outputs.front().line;
    std::vector<std::string> controls;
    for (const MapOutput& o : map.outputs) controls.push_back(o.control);
    throw InputError(map.file, line, 0,
                     "the map names no control of the rig (it names " + joined(controls, 4) +
                         "), expected some of " + joined(output_channels, 6));
  }
  if (!any_source) {
    // The terms of controls the rig has name no curve of the take.
    int line = first_term_line;
    for (const MapOutput& o : map.outputs) {
      if (output_index.count(o.control) && !o.terms.empty()) {
        line = o.terms.front().line;
        break;
      }
    }
    throw InputError(map.file, line, 0,
                     "the map names no curve of the take for the rig's controls (it names " +
                         joined(sources, 4) + "), expected some of " + joined(input_channels, 6));
  }
  return b;
}

std::vector<std::string> unbound_map_warnings(const LinearMap& map,
                                              const std::vector<std::string>& input_channels,
                                              const std::vector<std::string>& output_channels) {
  std::vector<std::string> lines;
  if (map.outputs.empty()) return lines;
  const BoundMap b = bind_linear_map(map, input_channels, output_channels);
  if (!b.unmatched_sources.empty()) {
    lines.push_back(map.file + ": " + std::to_string(b.unmatched_sources.size()) +
                    " curves are not channels of the source: " + joined(b.unmatched_sources, 6));
  }
  if (!b.unmatched_controls.empty()) {
    lines.push_back(map.file + ": " + std::to_string(b.unmatched_controls.size()) +
                    " controls are not outputs: " + joined(b.unmatched_controls, 6));
  }
  return lines;
}

}  // namespace retarget
