// The learnt map out: a fitted model's linear map (model_linear_map) and the text and csv files
// that read_linear_map reads back (format_linear_map). retarget/linear_map.h.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "retarget/adjustments.h"
#include "retarget/linear_map.h"
#include "retarget/model.h"
#include "retarget/model_map.h"
#include "sequence/error.h"

namespace retarget {
namespace {

// 17 significant digits: strtod gives the same double back.
std::string exact(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// A name the format can hold: one word (no blanks), and none of the format's separators.
void check_name(const std::string& name, const std::string& what, MapFormat format) {
  const char* bad = format == MapFormat::kCsv ? ",\"" : "=";
  bool blank = false;
  for (const char c : name) blank = blank || std::isspace(static_cast<unsigned char>(c));
  if (name.empty() || blank || name.find_first_of(bad) != std::string::npos ||
      (format == MapFormat::kText && (name.front() == '(' || name.front() == '#'))) {
    throw InputError(std::string("map: the ") + what + " name '" + name +
                     "' cannot be written as " +
                     (format == MapFormat::kCsv ? "csv (empty, with a blank, a comma or a quote)"
                                                : "text (empty, with a blank or =, or starting "
                                                  "with ( or #)"));
  }
}

void check_map(const LinearMap& map, MapFormat format) {
  for (const MapOutput& out : map.outputs) {
    check_name(out.control, "control", format);
    for (const MapTerm& t : out.terms) {
      check_name(t.source, "source", format);
      if (!std::isfinite(t.weight)) {
        throw InputError("map: control '" + out.control + "': the weight of '" + t.source +
                         "' is not finite");
      }
    }
    if (!std::isfinite(out.offset) || std::isnan(out.lower) || std::isnan(out.upper) ||
        out.lower == std::numeric_limits<double>::infinity() ||
        out.upper == -std::numeric_limits<double>::infinity()) {
      throw InputError("map: control '" + out.control + "': a non-finite offset or clamp");
    }
  }
}

std::string format_text(const LinearMap& map) {
  std::string s;
  if (!map.pose.empty()) s += map.pose + "\n\n";
  // Every control's offset first: it names every control, in the map's order.
  s += "(offset)\n";
  for (const MapOutput& out : map.outputs) s += out.control + " = " + exact(out.offset) + "\n";
  // Then one block per source, in the order the sources first appear.
  std::vector<std::string> sources;
  std::map<std::string, std::vector<std::pair<std::string, double>>> block;
  for (const MapOutput& out : map.outputs) {
    for (const MapTerm& t : out.terms) {
      auto& lines = block[t.source];
      if (lines.empty()) sources.push_back(t.source);
      lines.emplace_back(out.control, t.weight);
    }
  }
  for (const std::string& source : sources) {
    s += "\n" + source + "\n";
    for (const auto& [control, weight] : block[source]) {
      s += control + " = " + exact(weight) + "\n";
    }
  }
  for (const bool lower : {true, false}) {
    std::string lines;
    for (const MapOutput& out : map.outputs) {
      const double v = lower ? out.lower : out.upper;
      if (std::isfinite(v)) lines += out.control + " = " + exact(v) + "\n";
    }
    if (!lines.empty()) s += std::string("\n") + (lower ? "(min)" : "(max)") + "\n" + lines;
  }
  return s;
}

std::string format_csv(const LinearMap& map) {
  std::string s = "source,control,weight\n";
  for (const MapOutput& out : map.outputs) {
    for (const MapTerm& t : out.terms) {
      s += t.source + "," + out.control + "," + exact(t.weight) + "\n";
    }
    s += "(offset)," + out.control + "," + exact(out.offset) + "\n";
    if (std::isfinite(out.lower)) s += "(min)," + out.control + "," + exact(out.lower) + "\n";
    if (std::isfinite(out.upper)) s += "(max)," + out.control + "," + exact(out.upper) + "\n";
  }
  return s;
}

}  // namespace

std::string format_linear_map(const LinearMap& map, MapFormat format) {
  if (format != MapFormat::kText && format != MapFormat::kCsv) {
    throw InputError("map: format_linear_map writes text or csv (the scripts: map_scripts.h)");
  }
  check_map(map, format);
  return format == MapFormat::kText ? format_text(map) : format_csv(map);
}

namespace {

// The output's adjustment (retarget/adjustments.h) folded into its map: with u = x.w + b,
//   clamp(g * clamp(u, lo, hi) + o, min, max) = clamp((g w).x + (g b + o), LO, HI)
// where [LO, HI] is [g lo + o, g hi + o] (swapped for g < 0; no clamp for g = 0, where the result
// is the constant o) then clamped to [min, max], as apply() composes them. A curve is not linear.
void fold_adjustment(const OutputAdjustment& a, const std::string& control,
                     Eigen::VectorXd& weights, MapOutput& out) {
  if (!a.is_linear()) {
    throw InputError("output '" + control +
                     "' has a response curve among its adjustments, not a linear map (remove it "
                     "with apply --adjust or export before adding it)");
  }
  const double inf = std::numeric_limits<double>::infinity();
  if (a.gain == 0.0) {
    weights.setZero();
    out.offset = a.offset;
    out.lower = -inf;
    out.upper = inf;
  } else {
    weights *= a.gain;
    out.offset = a.gain * out.offset + a.offset;
    double lo = a.gain * out.lower + a.offset;
    double hi = a.gain * out.upper + a.offset;
    if (a.gain < 0) std::swap(lo, hi);
    out.lower = lo;
    out.upper = hi;
  }
  // Then [min, max] (min <= max: bind_adjustments refuses the others).
  if (out.upper < a.min) {
    out.lower = out.upper = a.min;  // every earlier result lies below min
  } else if (out.lower > a.max) {
    out.lower = out.upper = a.max;
  } else {
    out.lower = std::max(out.lower, a.min);
    out.upper = std::min(out.upper, a.max);
  }
}

}  // namespace

LinearMap model_linear_map(const Model& model) {
  const int D = model.input_dim();
  if (static_cast<int>(model.input_channels.size()) != D) {
    throw InputError("the model names none of its " + std::to_string(D) +
                     " source channels: a map needs their names");
  }
  LinearMap map;
  map.pose = model.method();
  const std::vector<std::string> controls = model.output_names();
  for (int j = 0; j < model.output_dim(); ++j) {
    const std::string& control = controls[static_cast<size_t>(j)];
    const OutputMap m = output_map(model, j);
    if (!m.linear) {
      const bool vowel = m.kind.rfind("rbf", 0) == 0;
      throw InputError("output '" + control + "' is " + (vowel ? "an " : "a ") + m.kind +
                       ", not a linear map");
    }
    MapOutput out;
    out.control = control;
    out.offset = m.bias;
    out.lower = m.lower;
    out.upper = m.upper;
    Eigen::VectorXd weights = m.weights;
    if (j < static_cast<int>(model.adjustments.size())) {
      fold_adjustment(model.adjustments[static_cast<size_t>(j)], control, weights, out);
    }
    for (int d = 0; d < D; ++d) {
      if (weights(d) != 0.0) {
        out.terms.push_back({model.input_channels[static_cast<size_t>(d)], weights(d), 0});
      }
    }
    map.outputs.push_back(std::move(out));
  }
  return map;
}

}  // namespace retarget
