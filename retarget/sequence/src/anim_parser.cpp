// The .anim parser: statements (anim_tokens.h) -> AnimFile (header lines, curves, keys).
#include <cmath>
#include <map>

#include "anim_tokens.h"
#include "sequence/anim.h"
#include "sequence/error.h"
#include "text_input.h"

namespace retarget {

using anim_detail::Parser;
using anim_detail::Statement;
using anim_detail::Token;
using anim_detail::tokenize;
using detail::quote;

namespace {

bool parse_tangent(const std::string& s, AnimTangent& t) {
  static const std::pair<const char*, AnimTangent> kNames[] = {
      {"spline", AnimTangent::kSpline},     {"linear", AnimTangent::kLinear},
      {"flat", AnimTangent::kFlat},         {"step", AnimTangent::kStep},
      {"stepnext", AnimTangent::kStepNext}, {"clamped", AnimTangent::kClamped},
      {"fixed", AnimTangent::kFixed},       {"plateau", AnimTangent::kPlateau},
      {"auto", AnimTangent::kAuto}};
  for (const auto& [name, value] : kNames) {
    if (s == name) {
      t = value;
      return true;
    }
  }
  return false;
}

bool parse_infinity(const std::string& s, AnimInfinity& v) {
  static const std::pair<const char*, AnimInfinity> kNames[] = {
      {"constant", AnimInfinity::kConstant},
      {"linear", AnimInfinity::kLinear},
      {"cycle", AnimInfinity::kCycle},
      {"cycleRelative", AnimInfinity::kCycleRelative},
      {"oscillate", AnimInfinity::kOscillate}};
  for (const auto& [name, value] : kNames) {
    if (s == name) {
      v = value;
      return true;
    }
  }
  return false;
}

double number(const Parser& p, const Token& t, const char* what) {
  double v;
  bool special;
  if (!detail::parse_double(t.text, v, special)) {
    p.fail(t.line, t.column,
           std::string(what) + ": found " + quote(t.text) + ", expected a finite number");
  }
  return v;
}

bool flag(const Parser& p, const Token& t, const char* what) {
  if (t.text == "0") return false;
  if (t.text == "1") return true;
  p.fail(t.line, t.column, std::string(what) + ": found " + quote(t.text) + ", expected 0 or 1");
}

std::string words_text(const Statement& s) {
  std::string out;
  for (const Token& t : s.words) out += (out.empty() ? "" : " ") + t.text;
  return out;
}

AnimKey parse_key(const Parser& p, const Statement& s, const AnimCurve& curve) {
  const auto& w = s.words;
  const Token& first = w.front();
  if (w.size() < 7) {
    p.fail(first.line, first.column,
           "key of " + curve.attribute_path + " on node " + curve.node + " has " +
               std::to_string(w.size()) +
               " fields, expected 7 (time value inTangent outTangent tanLock weightLock "
               "breakdown), or 9/11 with fixed tangents");
  }
  AnimKey k;
  k.time = number(p, w[0], "key time");
  k.value = number(p, w[1], "key value");
  if (!parse_tangent(w[2].text, k.in)) {
    p.fail(w[2].line, w[2].column,
           "unknown in-tangent type " + quote(w[2].text) +
               ", expected spline, linear, flat, step, stepnext, clamped, fixed, plateau or auto");
  }
  if (!parse_tangent(w[3].text, k.out)) {
    p.fail(w[3].line, w[3].column,
           "unknown out-tangent type " + quote(w[3].text) +
               ", expected spline, linear, flat, step, stepnext, clamped, fixed, plateau or auto");
  }
  const size_t expected =
      7 + (k.in == AnimTangent::kFixed ? 2 : 0) + (k.out == AnimTangent::kFixed ? 2 : 0);
  if (w.size() != expected) {
    std::string why;
    if (expected == 7) {
      why = "with " + w[2].text + "/" + w[3].text + " tangents";
    } else {
      why =
          "its fixed tangent(s) need an angle and a weight each (time value in out tanLock "
          "weightLock breakdown" +
          std::string(k.in == AnimTangent::kFixed ? " inAngle inWeight" : "") +
          (k.out == AnimTangent::kFixed ? " outAngle outWeight" : "") + ")";
    }
    const Token& at = w.size() > expected ? w[expected] : w.back();
    p.fail(at.line, at.column,
           "key of " + curve.attribute_path + " on node " + curve.node + " has " +
               std::to_string(w.size()) + " fields, expected " + std::to_string(expected) + ": " +
               why +
               (w.size() < expected ? "; the file looks truncated or written by a tool "
                                      "that leaves these fields out"
                                    : ""));
  }
  k.tangent_lock = flag(p, w[4], "tangent lock");
  k.weight_lock = flag(p, w[5], "weight lock");
  k.breakdown = flag(p, w[6], "breakdown");
  size_t i = 7;
  if (k.in == AnimTangent::kFixed) {
    k.in_angle = number(p, w[i], "in-tangent angle");
    k.in_weight = number(p, w[i + 1], "in-tangent weight");
    i += 2;
  }
  if (k.out == AnimTangent::kFixed) {
    k.out_angle = number(p, w[i], "out-tangent angle");
    k.out_weight = number(p, w[i + 1], "out-tangent weight");
  }
  return k;
}

void parse_anim_data(Parser& p, AnimCurve& curve, int open_line) {
  bool have_keys = false;
  auto truncated = [&](int line) {
    p.fail(line, 0,
           "file ends inside the animData block of " + curve.node + "." + curve.attribute +
               " (opened on line " + std::to_string(open_line) +
               "), expected '}': the file is truncated");
  };
  while (true) {
    Statement s = p.next();
    if (s.end.text.empty()) truncated(p.last_line());
    if (s.end.text == "}") {
      if (!s.words.empty()) {
        p.fail(s.words[0].line, s.words[0].column,
               "statement " + quote(words_text(s)) + " lacks its ';'");
      }
      break;
    }
    if (s.words.empty()) {
      p.fail(s.end.line, s.end.column, "unexpected " + quote(s.end.text) + " in animData");
    }
    const std::string& key = s.words[0].text;
    if (key == "keys") {
      if (s.end.text != "{" || s.words.size() != 1) {
        p.fail(s.words[0].line, s.words[0].column, "expected 'keys {'");
      }
      while (true) {
        Statement k = p.next();
        if (k.end.text.empty()) {
          p.fail(p.last_line(), 0,
                 "file ends inside the keys of " + curve.node + "." + curve.attribute +
                     " (animData opened on line " + std::to_string(open_line) +
                     "), expected '}': the file is truncated");
        }
        if (k.end.text == "}") {
          if (!k.words.empty()) {
            p.fail(k.words[0].line, k.words[0].column,
                   "key line " + quote(words_text(k)) + " lacks its ';'");
          }
          break;
        }
        if (k.end.text == "{" || k.words.empty()) {
          p.fail(k.end.line, k.end.column, "unexpected " + quote(k.end.text) + " among keys");
        }
        AnimKey key_value = parse_key(p, k, curve);
        if (!curve.keys.empty() && key_value.time <= curve.keys.back().time) {
          p.fail(k.words[0].line, k.words[0].column,
                 "key time " + k.words[0].text + " is not after the previous key's " +
                     detail::format_double(curve.keys.back().time) +
                     ", expected increasing key times");
        }
        curve.keys.push_back(key_value);
      }
      have_keys = true;
      continue;
    }
    if (s.end.text != ";") {
      p.fail(s.words[0].line, s.words[0].column,
             "unexpected " + quote(s.end.text) + " after " + quote(key));
    }
    if (s.words.size() < 2) {
      p.fail(s.words[0].line, s.words[0].column, quote(key) + " needs a value");
    }
    const Token& value = s.words[1];
    if (key == "input") {
      if (value.text != "time") {
        p.fail(value.line, value.column,
               "curve " + curve.node + "." + curve.attribute + " has input " + quote(value.text) +
                   " (a driven-key curve), expected 'time'");
      }
    } else if (key == "output") {
      curve.output = value.text;
    } else if (key == "weighted") {
      curve.weighted = flag(p, value, "weighted");
    } else if (key == "preInfinity" || key == "postInfinity") {
      AnimInfinity inf;
      if (!parse_infinity(value.text, inf)) {
        p.fail(value.line, value.column,
               "unknown " + key + " " + quote(value.text) +
                   ", expected constant, linear, cycle, cycleRelative or oscillate");
      }
      (key == "preInfinity" ? curve.pre : curve.post) = inf;
    }
    // Other animData statements (units, tangent defaults of newer versions) do not change values.
  }
  if (!have_keys || curve.keys.empty()) {
    p.fail(open_line, 0,
           "animData of " + curve.node + "." + curve.attribute +
               " has no keys, expected a "
               "'keys { ... }' block with at least one key");
  }
}

}  // namespace

// ---- File ------------------------------------------------------------------------------------

AnimFile parse_anim(const std::string& text, const std::string& file) {
  if (detail::is_blank(text)) throw InputError(file, 0, 0, "file is empty, expected a Maya .anim");
  Parser p(tokenize(text), file);
  AnimFile anim;
  {
    Statement first = p.next();
    if (first.words.empty() || first.words[0].text != "animVersion") {
      const int line = first.words.empty() ? first.end.line : first.words[0].line;
      p.fail(line, 1,
             "not a Maya .anim file: found " +
                 quote(first.words.empty() ? first.end.text : words_text(first)) +
                 ", expected 'animVersion 1.1;' first");
    }
  }
  bool seen_anim = false;
  while (!p.at_end()) {
    Statement s = p.next();
    if (s.words.empty()) {
      p.fail(s.end.line, s.end.column, "unexpected " + quote(s.end.text) + " at the top level");
    }
    const Token& key = s.words[0];
    if (s.end.text.empty()) {
      p.fail(key.line, key.column,
             "statement " + quote(words_text(s)) + " lacks its ';': the file is truncated");
    }
    if (key.text == "animData") {
      p.fail(key.line, key.column, "'animData' without an 'anim' line before it");
    }
    if (s.end.text != ";") {
      p.fail(s.end.line, s.end.column,
             "unexpected " + quote(s.end.text) + " after " + quote(words_text(s)));
    }
    if (key.text == "timeUnit") {
      if (seen_anim) p.fail(key.line, key.column, "'timeUnit' after the first curve");
      if (s.words.size() != 2) p.fail(key.line, key.column, "expected 'timeUnit <unit>;'");
      bool frame_rate = true;
      const double rate = anim_time_unit_rate(s.words[1].text, &frame_rate);
      if (rate <= 0) {
        p.fail(s.words[1].line, s.words[1].column,
               "unknown timeUnit " + quote(s.words[1].text) +
                   ", expected game, film, pal, ntsc, show, palf, ntscf, millisec, sec, min, hour "
                   "or <N>fps");
      }
      anim.time_unit = s.words[1].text;
      anim.units_per_second = rate;
      anim.unit_is_frame_rate = frame_rate;
    } else if (key.text == "linearUnit" && s.words.size() == 2) {
      anim.linear_unit = s.words[1].text;
    } else if (key.text == "angularUnit" && s.words.size() == 2) {
      anim.angular_unit = s.words[1].text;
    } else if (key.text == "anim") {
      seen_anim = true;
      AnimCurve curve;
      curve.line = key.line;
      const auto& w = s.words;
      if (w.size() == 7) {
        curve.attribute_path = w[1].text;
        curve.attribute = w[2].text;
        curve.node = w[3].text;
      } else if (w.size() == 5 || w.size() == 4 || w.size() == 2) {
        curve.node = w[1].text;  // node-only line
      } else {
        p.fail(key.line, key.column,
               "found " + quote(words_text(s)) +
                   ", expected 'anim <attributePath> <attribute> <node> <i> <j> <k>;' or "
                   "'anim <node> <i> <j> <k>;'");
      }
      const Statement next = p.peek();
      const bool has_data = !next.words.empty() && next.words[0].text == "animData";
      if (!has_data) {
        anim.static_lines.push_back(curve.attribute.empty() ? curve.node
                                                            : curve.node + "." + curve.attribute);
        continue;
      }
      Statement open = p.next();
      if (open.end.text != "{" || open.words.size() != 1) {
        p.fail(open.words[0].line, open.words[0].column, "expected 'animData {'");
      }
      if (curve.attribute.empty()) {
        p.fail(open.words[0].line, open.words[0].column,
               "animData follows the node-only line " + quote(words_text(s)) + " on line " +
                   std::to_string(key.line) + ", expected an attribute line before it");
      }
      parse_anim_data(p, curve, open.words[0].line);
      curve.prepare();
      anim.curves.push_back(std::move(curve));
    }
    // Other header statements (mayaVersion, startTime, endTime, ...) do not change the values.
  }
  return anim;
}

}  // namespace retarget
