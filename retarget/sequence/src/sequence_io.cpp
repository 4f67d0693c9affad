#include "sequence/sequence_io.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>

#include "base/atomic_file.h"
#include "sequence/anim.h"
#include "sequence/channel_names.h"
#include "sequence/csv.h"
#include "sequence/error.h"
#include "sequence/handedness.h"
#include "sequence/livelinkface.h"
#include "sequence/trackers.h"
#include "text_input.h"

namespace retarget {

namespace {

std::string extension_of(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

std::string first_line_of(const std::string& text) {
  size_t start = 0;
  // Skip a UTF-8 byte order mark and leading blank lines.
  if (text.compare(0, 3, "\xEF\xBB\xBF") == 0) start = 3;
  while (start < text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(start, end - start);
    if (!detail::is_blank(line)) {
      if (!line.empty() && line.back() == '\r') line.pop_back();
      return line;
    }
    start = end + 1;
  }
  return "";
}

// `AU12`, `AU12_r`: an action unit's intensity.
bool is_action_unit(const std::string& name) {
  if (name.size() < 3 || name.compare(0, 2, "AU") != 0) return false;
  size_t end = name.size();
  if (end > 4 && name.compare(end - 2, 2, "_r") == 0) end -= 2;
  for (size_t i = 2; i < end; ++i) {
    if (name[i] < '0' || name[i] > '9') return false;
  }
  return true;
}

bool is_arkit_shape(const std::string& name) {
  static const std::set<std::string> kCanonical = [] {
    std::set<std::string> set;
    for (const std::string& n : arkit_blendshape_names()) set.insert(canonical_channel_name(n));
    return set;
  }();
  return kCanonical.count(canonical_channel_name(name)) > 0;
}

bool starts_like_anim(const std::string& first_line) {
  size_t i = 0;
  while (i < first_line.size() && (first_line[i] == ' ' || first_line[i] == '\t')) ++i;
  return first_line.compare(i, 11, "animVersion") == 0;
}

SequenceFormat format_of(const std::string& path, const std::string& text) {
  const std::string line = first_line_of(text);
  if (is_livelinkface_header(line)) return SequenceFormat::kLiveLinkFace;
  if (is_openface_header(line)) return SequenceFormat::kOpenFace;
  if (starts_like_anim(line)) return SequenceFormat::kAnim;
  if (looks_like_audio2face(text)) return SequenceFormat::kAudio2Face;
  if (looks_like_mediapipe(text)) return SequenceFormat::kMediaPipe;
  const std::string ext = extension_of(path);
  if (ext == ".anim") return SequenceFormat::kAnim;
  if (ext == ".csv") return SequenceFormat::kCsv;
  return SequenceFormat::kUnknown;
}

}  // namespace

SequenceFormat sniff_sequence_format(const std::string& path) {
  const std::string ext = extension_of(path);
  std::string text = detail::read_text_file(path);  // throws for missing files and directories
  if (ext != ".csv" && ext != ".anim" && ext != ".txt" && ext != ".json" && ext != ".jsonl" &&
      ext != "") {
    // Other extensions (.obj, .ply, .glb, ...): only a sequence's own content makes it one.
    return format_of("", text);
  }
  return format_of(path, text);
}

static Sequence parse_sequence(const std::string& text, const std::string& path,
                               const ReadOptions& options) {
  switch (format_of(path, text)) {
    case SequenceFormat::kLiveLinkFace:
      return parse_livelinkface(text, path, options);
    case SequenceFormat::kOpenFace:
      return parse_openface(text, path, options);
    case SequenceFormat::kAnim:
      return anim_to_sequence(parse_anim(text, path), path, options);
    case SequenceFormat::kAudio2Face:
      return parse_audio2face(text, path, options);
    case SequenceFormat::kMediaPipe:
      return parse_mediapipe(text, path, options);
    case SequenceFormat::kCsv:
      return parse_csv(text, path, options);
    case SequenceFormat::kUnknown:
      break;
  }
  throw InputError(path, 0, 0,
                   "not a sequence file: expected a .csv (generic, Live Link Face or OpenFace), "
                   "a Maya .anim, an Audio2Face or a MediaPipe blendshape JSON");
}

Sequence read_sequence(const std::string& path, const ReadOptions& options) {
  std::string text = detail::read_text_file(path);
  if (text.compare(0, 3, "\xEF\xBB\xBF") == 0) text.erase(0, 3);
  Sequence seq = parse_sequence(text, path, options);
  apply_scale(seq, options.scale);
  apply_handedness(seq, options.mirror, options.swap, path);
  return seq;
}

bool is_shape_channel(const Sequence& s, int j) {
  if (s.format == "audio2face" || s.format == "mediapipe") return true;
  return is_action_unit(s.channels[j]) || is_arkit_shape(s.channels[j]);
}

void apply_scale(Sequence& s, double scale) {
  if (scale == 1.0 || s.num_channels() == 0) return;
  std::vector<int> shapes;
  for (int j = 0; j < s.num_channels(); ++j) {
    if (is_shape_channel(s, j)) shapes.push_back(j);
  }
  double factor = scale;
  std::string why;
  if (scale == kAutoScale) {
    if (shapes.empty()) return;
    double largest = 0;
    bool all_units = true;
    for (int j : shapes) {
      all_units = all_units && is_action_unit(s.channels[j]);
      for (int r = 0; r < s.num_frames(); ++r) {
        if (s.is_valid(r)) largest = std::max(largest, std::abs(s.values(r, j)));
      }
    }
    const std::string reach = "shape values reach " + detail::format_double(largest);
    if (s.format == "openface") {
      factor = 0.2, why = "OpenFace AU intensities are 0-5";
    } else if (largest <= 1.5) {
      return;  // 0-1 as written
    } else if (all_units && largest <= 5.5) {
      factor = 0.2, why = reach + ": read as AU intensities 0-5";
    } else if (largest <= 110) {
      factor = 0.01, why = reach + ": read as 0-100 (iFacialMocap)";
    } else {
      s.notes.push_back("scale: " + reach +
                        ", more than 0-1, 0-5 or 0-100: left as written (--scale)");
      return;
    }
  } else {
    why = "--scale " + detail::format_double(scale);
  }
  if (shapes.empty()) {
    for (int j = 0; j < s.num_channels(); ++j) shapes.push_back(j);
  }
  for (int j : shapes) s.values.col(j) *= factor;
  s.notes.push_back("scale: " + why + ": " + std::to_string(shapes.size()) +
                    " shape channel(s) x " + detail::format_double(factor) +
                    (scale == kAutoScale ? " (auto; --scale 1 keeps the values as written)" : ""));
}

Sequence select_for_writing(const Sequence& in, const WriteOptions& options) {
  std::vector<int> columns;
  if (options.channels.empty()) {
    for (int j = 0; j < in.num_channels(); ++j) columns.push_back(j);
  } else {
    for (const std::string& want : options.channels) {
      int j = in.channel_index(want);
      if (j < 0) {
        const std::string canon = canonical_channel_name(want);
        for (int k = 0; k < in.num_channels(); ++k) {
          if (canonical_channel_name(in.channels[k]) != canon) continue;
          if (j >= 0) {
            throw InputError("--channels", 0, 0,
                             "channel " + detail::quote(want) + " matches both " +
                                 detail::quote(in.channels[j]) + " and " +
                                 detail::quote(in.channels[k]) + "; give the exact name");
          }
          j = k;
        }
      }
      if (j < 0) {
        std::string list;
        for (int k = 0; k < in.num_channels() && k < 12; ++k)
          list += (k ? ", " : "") + in.channels[k];
        if (in.num_channels() > 12) list += ", ...";
        throw InputError("--channels", 0, 0,
                         "no channel named " + detail::quote(want) + "; the sequence has " +
                             std::to_string(in.num_channels()) + ": " + list);
      }
      columns.push_back(j);
    }
  }
  std::vector<int> rows;
  for (int r = 0; r < in.num_frames(); ++r) {
    if (!options.drop_invalid || in.is_valid(r)) rows.push_back(r);
  }
  Sequence out;
  out.format = in.format;
  out.fps = in.fps;
  out.notes = in.notes;
  for (int j : columns) out.channels.push_back(in.channels[j]);
  out.values.resize(static_cast<int>(rows.size()), static_cast<int>(columns.size()));
  for (size_t r = 0; r < rows.size(); ++r) {
    for (size_t j = 0; j < columns.size(); ++j) {
      out.values(static_cast<int>(r), static_cast<int>(j)) = in.values(rows[r], columns[j]);
    }
    out.frames.push_back(in.frames.empty() ? rows[r] : in.frames[rows[r]]);
    if (!in.timecodes.empty()) out.timecodes.push_back(in.timecodes[rows[r]]);
    out.valid.push_back(in.is_valid(rows[r]) ? 1 : 0);
  }
  return out;
}

void write_sequence(const Sequence& sequence, const std::string& path,
                    const WriteOptions& options) {
  const std::string ext = extension_of(path);
  if (ext != ".csv" && ext != ".anim") {
    throw InputError(path, 0, 0,
                     "unknown output format " + detail::quote(ext.empty() ? path : ext) +
                         ", expected a .csv or .anim file name");
  }
  const Sequence seq = select_for_writing(sequence, options);
  for (int r = 0; r < seq.num_frames(); ++r) {
    for (int j = 0; j < seq.num_channels(); ++j) {
      if (!std::isfinite(seq.values(r, j))) {
        throw InputError(path, 0, 0,
                         "refusing to write a non-finite value: channel " +
                             detail::quote(seq.channels[j]) + ", frame " +
                             std::to_string(seq.frames[r]));
      }
    }
  }
  // Format into memory first so that a refusal (bad name, unknown rate) creates no file at all.
  std::ostringstream text;
  if (ext == ".csv") {
    write_csv(seq, text);
  } else {
    write_anim(seq, text, options, path);
  }
  const std::string content = text.str();
  rigmap::write_file_atomically(
      path, [&](std::ostream& out) { out.write(content.data(), content.size()); });
}

double parse_scale(const std::string& text, const std::string& where) {
  if (text == "auto") return kAutoScale;
  double v;
  bool special;
  if (!detail::parse_double(text, v, special) || !(v > 0)) {
    throw InputError(where, 0, 0,
                     "scale " + detail::quote(text) +
                         ": expected auto or a factor above 0 (0.01 for 0-100 values, 0.2 for "
                         "0-5, 1 for as written)");
  }
  return v;
}

std::string describe_format(const std::string& format) {
  if (format == "livelinkface") return "Live Link Face CSV";
  if (format == "csv") return "generic CSV";
  if (format == "anim") return "Maya .anim";
  if (format == "builtin") return "built-in (generated in code)";
  if (format == "audio2face") return "NVIDIA Audio2Face JSON";
  if (format == "openface") return "OpenFace CSV";
  if (format == "mediapipe") return "MediaPipe Face Landmarker JSON";
  return format;
}

}  // namespace retarget
