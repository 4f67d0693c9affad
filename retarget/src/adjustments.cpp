#include "retarget/adjustments.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "adjustments_json.h"
#include "sequence/error.h"
#include "sequence/json_place.h"

namespace retarget {
namespace {

using nlohmann::json;

const char* const kAdjustKeys = "gain, offset, min, max, curve";

std::string shortest_number(double v) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, result.ptr);
}

std::string trim_blanks(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t");
  if (a == std::string::npos) return "";
  const size_t b = s.find_last_not_of(" \t");
  return s.substr(a, b - a + 1);
}

// A finite number taking the whole text, or nothing.
std::optional<double> finite_number_text(const std::string& text) {
  const std::string t = trim_blanks(text);
  if (t.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(t.c_str(), &end);
  if (end != t.c_str() + t.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

// "" when the curve is usable, else what is wrong and at which point.
std::string curve_problem(const std::vector<CurvePoint>& curve, size_t* bad_point) {
  if (curve.size() < 2) {
    *bad_point = curve.size();
    return "a curve needs at least 2 points [input, output]";
  }
  for (size_t i = 1; i < curve.size(); ++i) {
    if (!(curve[i].input > curve[i - 1].input)) {
      *bad_point = i;
      return "points must be sorted by input (each input above the one before: " +
             shortest_number(curve[i].input) + " follows " + shortest_number(curve[i - 1].input) +
             ")";
    }
  }
  return "";
}

}  // namespace

bool OutputAdjustment::is_identity() const {
  return gain == 1.0 && offset == 0.0 && std::isinf(min) && min < 0 && std::isinf(max) && max > 0 &&
         curve.empty();
}

double evaluate_curve(const std::vector<CurvePoint>& curve, double x) {
  if (x <= curve.front().input) return curve.front().output;
  if (x >= curve.back().input) return curve.back().output;
  // The first point whose input is above x; x lies in [before.input, after.input).
  const auto after = std::upper_bound(curve.begin(), curve.end(), x,
                                      [](double v, const CurvePoint& p) { return v < p.input; });
  const CurvePoint& b = *after;
  const CurvePoint& a = *(after - 1);
  const double t = (x - a.input) / (b.input - a.input);
  return a.output + t * (b.output - a.output);
}

double OutputAdjustment::apply(double y) const {
  double v = std::min(std::max(gain * y + offset, min), max);
  if (!curve.empty()) v = evaluate_curve(curve, v);
  return v;
}

void AdjustmentSpec::append(const AdjustmentSpec& more) {
  entries.insert(entries.end(), more.entries.begin(), more.entries.end());
}

AdjustmentSpec parse_adjust_flag(const std::string& text, const std::string& flag) {
  auto fail = [&](const std::string& message) {
    throw InputError(flag, 0, 0, "'" + text + "': " + message);
  };
  const size_t colon = text.find(':');
  if (colon == std::string::npos || trim_blanks(text.substr(0, colon)).empty()) {
    fail("expected OUTPUT:KEY=VALUE,... (keys " + std::string(kAdjustKeys) + ")");
  }
  AdjustmentEntry entry;
  entry.output = trim_blanks(text.substr(0, colon));
  entry.where = flag;
  const std::string rest = text.substr(colon + 1);
  if (trim_blanks(rest).empty()) fail("no KEY=VALUE after '" + entry.output + ":'");
  std::stringstream items(rest);
  std::string item;
  while (std::getline(items, item, ',')) {
    const size_t eq = item.find('=');
    const std::string key = trim_blanks(item.substr(0, eq));
    if (eq == std::string::npos) fail("expected KEY=VALUE, found '" + trim_blanks(item) + "'");
    const std::string value = trim_blanks(item.substr(eq + 1));
    if (key == "gain" || key == "offset" || key == "min" || key == "max") {
      std::optional<double> v = finite_number_text(value);
      if (!v && (key == "min" || key == "max") && value == "none") {
        v = key == "min" ? -std::numeric_limits<double>::infinity()
                         : std::numeric_limits<double>::infinity();
      }
      if (!v) {
        fail(key + ": expected a finite number" +
             std::string(key == "min" || key == "max" ? " or none" : "") + ", found '" + value +
             "'");
      }
      (key == "gain"     ? entry.gain
       : key == "offset" ? entry.offset
       : key == "min"    ? entry.min
                         : entry.max) = *v;
    } else if (key == "curve") {
      std::vector<CurvePoint> curve;
      std::stringstream points(value);
      std::string point;
      while (std::getline(points, point, ';')) {
        const size_t c = point.find(':');
        const std::optional<double> in =
            c == std::string::npos ? std::nullopt : finite_number_text(point.substr(0, c));
        const std::optional<double> out =
            c == std::string::npos ? std::nullopt : finite_number_text(point.substr(c + 1));
        if (!in || !out) {
          fail("curve point " + std::to_string(curve.size() + 1) +
               ": expected INPUT:OUTPUT (two finite numbers), found '" + trim_blanks(point) + "'");
        }
        curve.push_back({*in, *out});
      }
      size_t bad = 0;
      const std::string problem = curve_problem(curve, &bad);
      if (!problem.empty()) fail("curve: " + problem);
      entry.curve = curve;
    } else {
      fail("unknown key '" + key + "' (expected " + kAdjustKeys + ")");
    }
  }
  AdjustmentSpec spec;
  spec.entries.push_back(std::move(entry));
  return spec;
}

namespace detail {

std::string adjustment_key_path(const std::string& prefix, const std::vector<std::string>& steps) {
  std::string path = prefix;
  for (const std::string& s : steps) {
    if (!s.empty() && s[0] == '[') {
      path += s;
    } else {
      path += (path.empty() ? "" : ".") + s;
    }
  }
  return path;
}

AdjustmentSpec adjustments_from_json(const json& j) {
  auto fail = [](std::vector<std::string> steps, const std::string& message) {
    throw AdjustmentKeyError{std::move(steps), message};
  };
  if (!j.is_object()) {
    fail({}, "expected an object of output name -> {" + std::string(kAdjustKeys) + "}, found " +
                 j.dump().substr(0, 40));
  }
  AdjustmentSpec spec;
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string& name = it.key();
    const json& a = it.value();
    if (!a.is_object()) {
      fail({name}, "expected an object with keys " + std::string(kAdjustKeys) + ", found " +
                       a.dump().substr(0, 40));
    }
    AdjustmentEntry entry;
    entry.output = name;
    for (auto k = a.begin(); k != a.end(); ++k) {
      const std::string& key = k.key();
      const json& v = k.value();
      const bool bound = key == "min" || key == "max";
      if (key == "gain" || key == "offset" || bound) {
        double d = 0;
        if (bound && v.is_null()) {
          d = key == "min" ? -std::numeric_limits<double>::infinity()
                           : std::numeric_limits<double>::infinity();
        } else if (!v.is_number() || !std::isfinite(v.get<double>())) {
          fail({name, key}, std::string("expected a number") + (bound ? " or null" : "") +
                                ", found " + v.dump().substr(0, 40));
        } else {
          d = v.get<double>();
        }
        (key == "gain"     ? entry.gain
         : key == "offset" ? entry.offset
         : key == "min"    ? entry.min
                           : entry.max) = d;
      } else if (key == "curve") {
        if (!v.is_array()) {
          fail({name, key},
               "expected a list of points [input, output], found " + v.dump().substr(0, 40));
        }
        std::vector<CurvePoint> curve;
        for (size_t i = 0; i < v.size(); ++i) {
          const json& p = v[i];
          if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number() ||
              !std::isfinite(p[0].get<double>()) || !std::isfinite(p[1].get<double>())) {
            fail({name, key, "[" + std::to_string(i) + "]"},
                 "expected a point [input, output] (two finite numbers), found " +
                     p.dump().substr(0, 40));
          }
          curve.push_back({p[0].get<double>(), p[1].get<double>()});
        }
        size_t bad = 0;
        const std::string problem = curve_problem(curve, &bad);
        if (!problem.empty()) {
          std::vector<std::string> steps = {name, key};
          if (bad < curve.size()) steps.push_back("[" + std::to_string(bad) + "]");
          fail(steps, problem);
        }
        entry.curve = curve;
      } else {
        fail({name, key}, "unknown key (expected " + std::string(kAdjustKeys) + ")");
      }
    }
    spec.entries.push_back(std::move(entry));
  }
  return spec;
}

json adjustments_to_json(const std::vector<OutputAdjustment>& adjustments,
                         const std::vector<std::string>& names) {
  json j = json::object();
  for (size_t i = 0; i < adjustments.size(); ++i) {
    const OutputAdjustment& a = adjustments[i];
    if (a.is_identity()) continue;
    json o = json::object();
    if (a.gain != 1.0) o["gain"] = a.gain;
    if (a.offset != 0.0) o["offset"] = a.offset;
    if (std::isfinite(a.min)) o["min"] = a.min;
    if (std::isfinite(a.max)) o["max"] = a.max;
    if (!a.curve.empty()) {
      json curve = json::array();
      for (const CurvePoint& p : a.curve) curve.push_back({p.input, p.output});
      o["curve"] = curve;
    }
    j[names[i]] = o;
  }
  return j;
}

}  // namespace detail

AdjustmentSpec parse_adjustments_json(const std::string& text, const std::string& file,
                                      const std::string& key_prefix, bool locate) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    const JsonPlace place = json_byte_place(text, e.byte);
    throw InputError(file, locate ? place.line : 0, locate ? place.column : 0,
                     "not valid JSON: " + std::string(e.what()));
  } catch (const json::exception& e) {  // e.g. a number too large for a double
    throw InputError(file, 0, 0, "not valid JSON: " + std::string(e.what()));
  }
  try {
    AdjustmentSpec spec = detail::adjustments_from_json(j);
    for (AdjustmentEntry& e : spec.entries) {
      JsonPlace place;
      if (locate) place = json_place(text, {e.output});
      e.where = InputError(file, place.line, place.column,
                           detail::adjustment_key_path(key_prefix, {e.output}))
                    .what();
    }
    return spec;
  } catch (const detail::AdjustmentKeyError& e) {
    JsonPlace place;
    if (locate) {
      std::vector<std::string> steps;
      for (const std::string& s : e.steps) {
        steps.push_back(!s.empty() && s[0] == '[' ? s.substr(1, s.size() - 2) : s);
      }
      place = json_place(text, steps);
    }
    const std::string path = detail::adjustment_key_path(key_prefix, e.steps);
    throw InputError(file, place.line, place.column,
                     path.empty() ? e.message : path + ": " + e.message);
  }
}

AdjustmentSpec read_adjustments_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, 0, "cannot open the adjustments file");
  std::stringstream text;
  text << in.rdbuf();
  return parse_adjustments_json(text.str(), path);
}

std::vector<OutputAdjustment> bind_adjustments(const AdjustmentSpec& spec,
                                               const std::vector<std::string>& outputs,
                                               const std::vector<OutputAdjustment>& base) {
  std::vector<OutputAdjustment> bound = base;
  bound.resize(outputs.size());
  for (const AdjustmentEntry& e : spec.entries) {
    const auto it = std::find(outputs.begin(), outputs.end(), e.output);
    if (it == outputs.end()) {
      std::string list;
      for (const std::string& o : outputs) list += (list.empty() ? "" : ", ") + o;
      throw InputError(e.where, 0, 0, "unknown output '" + e.output + "' (outputs: " + list + ")");
    }
    OutputAdjustment& a = bound[static_cast<size_t>(it - outputs.begin())];
    if (e.gain) a.gain = *e.gain;
    if (e.offset) a.offset = *e.offset;
    if (e.min) a.min = *e.min;
    if (e.max) a.max = *e.max;
    if (e.curve) a.curve = *e.curve;
    if (a.min > a.max) {
      throw InputError(e.where, 0, 0,
                       "min " + shortest_number(a.min) + " is above max " + shortest_number(a.max) +
                           " (output '" + e.output + "')");
    }
  }
  for (const OutputAdjustment& a : bound) {
    if (!a.is_identity()) return bound;
  }
  return {};
}

void apply_adjustments(const std::vector<OutputAdjustment>& adjustments, Eigen::MatrixXd& F) {
  if (adjustments.empty()) return;
  for (long j = 0; j < F.cols(); ++j) {
    const OutputAdjustment& a = adjustments[static_cast<size_t>(j)];
    if (a.is_identity()) continue;
    for (long i = 0; i < F.rows(); ++i) F(i, j) = a.apply(F(i, j));
  }
}

std::string format_adjustment(const OutputAdjustment& a) {
  std::string s;
  auto add = [&](const std::string& item) { s += (s.empty() ? "" : ",") + item; };
  if (a.gain != 1.0) add("gain=" + shortest_number(a.gain));
  if (a.offset != 0.0) add("offset=" + shortest_number(a.offset));
  if (std::isfinite(a.min)) add("min=" + shortest_number(a.min));
  if (std::isfinite(a.max)) add("max=" + shortest_number(a.max));
  if (!a.curve.empty()) {
    std::string c;
    for (const CurvePoint& p : a.curve) {
      c += (c.empty() ? "" : ";") + shortest_number(p.input) + ":" + shortest_number(p.output);
    }
    add("curve=" + c);
  }
  return s;
}

std::vector<std::string> adjustment_lines(const std::vector<OutputAdjustment>& adjustments,
                                          const std::vector<std::string>& names) {
  std::vector<std::string> lines;
  for (size_t j = 0; j < adjustments.size(); ++j) {
    if (adjustments[j].is_identity()) continue;
    const std::string name =
        names.size() == adjustments.size() ? names[j] : "p" + std::to_string(j);
    lines.push_back(name + ": " + format_adjustment(adjustments[j]));
  }
  return lines;
}

}  // namespace retarget
