// Writing a Sequence as a Maya .anim: one curve per channel, linear tangents, a key per frame.
#include <cmath>
#include <map>
#include <ostream>

#include "sequence/anim.h"
#include "sequence/error.h"
#include "text_input.h"

namespace retarget {

using detail::quote;

namespace {

bool is_identifier(const std::string& s, bool allow_namespace) {
  if (s.empty() || (s[0] >= '0' && s[0] <= '9')) return false;
  for (char c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || (allow_namespace && c == ':');
    if (!ok) return false;
  }
  return true;
}

}  // namespace

void write_anim(const Sequence& seq, std::ostream& out, const WriteOptions& options,
                const std::string& file) {
  const std::string unit = anim_time_unit_for_fps(seq.fps);
  if (unit.empty()) {
    throw InputError(file, 0, 0,
                     "frame rate " + detail::format_double(seq.fps) +
                         " fps has no Maya timeUnit, expected 15, 24, 25, 30, 48, 50, 60, an "
                         "integer rate or an NTSC rate (23.976, 29.97, 59.94); use --fps");
  }
  if (!is_identifier(options.node, true)) {
    throw InputError(
        "--node", 0, 0,
        "node name " + quote(options.node) +
            " is not a Maya name (letters, digits, '_', ':'; not starting with a digit)");
  }
  struct Target {
    std::string node, attribute;
  };
  std::vector<Target> targets;
  for (const std::string& name : seq.channels) {
    Target t{options.node, name};
    const size_t dot = name.rfind('.');
    if (dot != std::string::npos) t = {name.substr(0, dot), name.substr(dot + 1)};
    if (!is_identifier(t.attribute, false) || !is_identifier(t.node, true)) {
      throw InputError(file, 0, 0,
                       "channel " + quote(name) +
                           " cannot be a Maya attribute (letters, digits, '_', not starting with "
                           "a digit; 'node.attribute' to name the node)");
    }
    targets.push_back(t);
  }
  const int n = seq.num_frames();
  if (n == 0) throw InputError(file, 0, 0, "no frames to write: a Maya curve needs a key");
  auto frame = [&](int r) { return seq.frames.empty() ? static_cast<int64_t>(r) : seq.frames[r]; };
  out << "animVersion 1.1;\n";
  out << "timeUnit " << unit << ";\n";
  out << "linearUnit cm;\nangularUnit deg;\n";
  if (n > 0) out << "startTime " << frame(0) << ";\nendTime " << frame(n - 1) << ";\n";
  std::map<std::string, int> index_in_node;
  for (int j = 0; j < seq.num_channels(); ++j) {
    const Target& t = targets[j];
    const int index = index_in_node[t.node]++;
    out << "anim " << t.attribute << ' ' << t.attribute << ' ' << t.node << " 0 1 " << index
        << ";\n";
    out << "animData {\n  input time;\n  output unitless;\n  weighted 0;\n"
           "  preInfinity constant;\n  postInfinity constant;\n  keys {\n";
    for (int r = 0; r < n; ++r) {
      out << "    " << frame(r) << ' ' << detail::format_double(seq.values(r, j))
          << " linear linear 1 0 0;\n";
    }
    out << "  }\n}\n";
  }
}

}  // namespace retarget
