// Sampling an AnimFile on whole frames into a Sequence (read_anim), and Maya's time units.
#include <algorithm>
#include <cmath>
#include <map>

#include "sequence/anim.h"
#include "sequence/error.h"
#include "text_input.h"

namespace retarget {

using detail::quote;

namespace {

constexpr double kOnFrame = 1e-3;  // key times this close to an integer frame are on it
constexpr int64_t kMaxFrames = 10000000;
constexpr int64_t kMaxValues = 100000000;  // frames x curves sampled (800 MB of doubles)

}  // namespace

// ---- Time units ------------------------------------------------------------------------------

double anim_time_unit_rate(const std::string& unit, bool* is_frame_rate) {
  static const std::pair<const char*, double> kFrames[] = {
      {"game", 15}, {"film", 24}, {"pal", 25},   {"ntsc", 30},
      {"show", 48}, {"palf", 50}, {"ntscf", 60}, {"29.97df", 30000.0 / 1001.0}};
  static const std::pair<const char*, double> kClock[] = {
      {"millisec", 1000}, {"sec", 1}, {"min", 1.0 / 60}, {"hour", 1.0 / 3600}};
  if (is_frame_rate) *is_frame_rate = true;
  for (const auto& [name, rate] : kFrames) {
    if (unit == name) return rate;
  }
  for (const auto& [name, rate] : kClock) {
    if (unit == name) {
      if (is_frame_rate) *is_frame_rate = false;
      return rate;
    }
  }
  if (unit.size() > 3 && unit.compare(unit.size() - 3, 3, "fps") == 0) {
    double r;
    bool special;
    const std::string n = unit.substr(0, unit.size() - 3);
    if (!n.empty() && n[0] >= '0' && n[0] <= '9' && detail::parse_double(n, r, special) && r > 0 &&
        r <= 1e6) {
      // Maya's NTSC-derived rates are exact ratios.
      if (n == "23.976") return 24000.0 / 1001.0;
      if (n == "29.97") return 30000.0 / 1001.0;
      if (n == "47.952") return 48000.0 / 1001.0;
      if (n == "59.94") return 60000.0 / 1001.0;
      if (n == "119.88") return 120000.0 / 1001.0;
      return r;
    }
  }
  return 0;
}

std::string anim_time_unit_for_fps(double fps) {
  static const std::pair<const char*, double> kNames[] = {{"game", 15}, {"film", 24}, {"pal", 25},
                                                          {"ntsc", 30}, {"show", 48}, {"palf", 50},
                                                          {"ntscf", 60}};
  if (!(fps > 0) || !std::isfinite(fps)) return "";
  for (const auto& [name, rate] : kNames) {
    if (std::abs(fps - rate) < 1e-9) return name;
  }
  static const std::pair<const char*, double> kNtsc[] = {{"23.976fps", 24000.0 / 1001.0},
                                                         {"29.97fps", 30000.0 / 1001.0},
                                                         {"47.952fps", 48000.0 / 1001.0},
                                                         {"59.94fps", 60000.0 / 1001.0},
                                                         {"119.88fps", 120000.0 / 1001.0}};
  for (const auto& [name, rate] : kNtsc) {
    if (std::abs(fps - rate) < 1e-3) return name;
  }
  const double r = std::round(fps);
  if (std::abs(fps - r) < 1e-9 && r >= 1 && r <= 48000) {
    return std::to_string(static_cast<long long>(r)) + "fps";
  }
  return "";
}

Sequence anim_to_sequence(const AnimFile& anim, const std::string& file,
                          const ReadOptions& options) {
  std::vector<const AnimCurve*> curves;
  std::vector<std::string> nodes;
  for (const AnimCurve& c : anim.curves) {
    if (std::find(nodes.begin(), nodes.end(), c.node) == nodes.end()) nodes.push_back(c.node);
    if (options.node.empty() || c.node == options.node) curves.push_back(&c);
  }
  if (curves.empty()) {
    if (anim.curves.empty()) {
      throw InputError(file, 0, 0,
                       "no animated curves: every 'anim' line lacks animData (" +
                           std::to_string(anim.static_lines.size()) + " static line(s))");
    }
    std::string list;
    for (const std::string& n : nodes) list += (list.empty() ? "" : ", ") + n;
    throw InputError(file, 0, 0,
                     "no curves on node " + quote(options.node) + "; nodes with curves: " + list);
  }
  if (curves.size() > detail::kMaxChannels) {
    throw InputError(file, 0, 0,
                     std::to_string(curves.size()) + " curves, more than the " +
                         std::to_string(detail::kMaxChannels) + " channels a sequence may hold");
  }
  bool one_node = true;
  for (const AnimCurve* c : curves) one_node = one_node && c->node == curves[0]->node;

  Sequence seq;
  seq.format = "anim";
  std::map<std::string, int> name_line;
  for (const AnimCurve* c : curves) {
    const std::string name = one_node ? c->attribute : c->node + "." + c->attribute;
    auto [it, inserted] = name_line.emplace(name, c->line);
    if (!inserted) {
      throw InputError(file, c->line, 0,
                       "a second curve for " + quote(name) + " (the first is on line " +
                           std::to_string(it->second) + ")");
    }
    seq.channels.push_back(name);
  }
  const double rate =
      options.fps > 0 ? options.fps : (anim.unit_is_frame_rate ? anim.units_per_second : 30.0);
  const double units_per_frame = anim.units_per_second / rate;
  double t_min = curves[0]->keys.front().time, t_max = curves[0]->keys.back().time;
  for (const AnimCurve* c : curves) {
    t_min = std::min(t_min, c->keys.front().time);
    t_max = std::max(t_max, c->keys.back().time);
  }
  const double f_lo = t_min / units_per_frame, f_hi = t_max / units_per_frame;
  if (!(std::abs(f_lo) < 1e15 && std::abs(f_hi) < 1e15)) {
    throw InputError(file, 0, 0,
                     "key times reach beyond frame +-1e15 (at this time unit), expected "
                     "keys within it");
  }
  if ((f_hi - f_lo + 1) * static_cast<double>(curves.size()) > static_cast<double>(kMaxValues)) {
    throw InputError(file, 0, 0,
                     "key times span " + detail::format_double(f_hi - f_lo) + " frames of " +
                         std::to_string(curves.size()) + " curves, more than the " +
                         std::to_string(kMaxValues) + " samples a sequence may hold");
  }
  if (f_hi - f_lo > static_cast<double>(kMaxFrames)) {
    throw InputError(file, 0, 0,
                     "key times span " + detail::format_double(f_hi - f_lo) +
                         " frames, more than the 10,000,000 a sequence may hold");
  }
  int64_t first = static_cast<int64_t>(std::ceil(f_lo - kOnFrame));
  int64_t last = static_cast<int64_t>(std::floor(f_hi + kOnFrame));
  if (last < first) first = last = static_cast<int64_t>(std::llround(f_lo));
  const int n = static_cast<int>(last - first + 1);
  seq.values.resize(n, static_cast<int>(curves.size()));
  seq.frames.resize(n);
  for (int r = 0; r < n; ++r) {
    seq.frames[r] = first + r;
    const double t = static_cast<double>(first + r) * units_per_frame;
    for (size_t j = 0; j < curves.size(); ++j)
      seq.values(r, static_cast<int>(j)) = curves[j]->evaluate(t);
  }
  seq.valid.assign(n, 1);
  seq.fps = rate;
  int keys = 0;
  for (const AnimCurve* c : curves) keys += static_cast<int>(c->keys.size());
  seq.notes.push_back(std::to_string(curves.size()) + " curve(s), " + std::to_string(keys) +
                      " key(s), timeUnit " + anim.time_unit + ", sampled at each frame " +
                      std::to_string(first) + ".." + std::to_string(last) + " (" +
                      detail::format_double(rate) + " fps)");
  if (!anim.static_lines.empty()) {
    seq.notes.push_back(std::to_string(anim.static_lines.size()) +
                        " 'anim' line(s) without animData (node-only or static): no channel");
  }
  return seq;
}

Sequence read_anim(const std::string& path, const ReadOptions& options) {
  const AnimFile anim = parse_anim(detail::read_text_file(path), path);
  return anim_to_sequence(anim, path, options);
}

}  // namespace retarget
