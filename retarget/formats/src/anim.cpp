#include "retarget/anim.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <ostream>

#include "retarget/error.h"
#include "text_input.h"

namespace retarget {

using detail::quote;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kMaxSlope = 1e7;           // a vertical fixed tangent
constexpr double kClampedTolerance = 0.05;  // Maya's clamped tangents: "close in value"
constexpr double kOnFrame = 1e-3;           // key times this close to an integer frame are on it
constexpr int64_t kMaxFrames = 10000000;
constexpr int64_t kMaxValues = 100000000;  // frames x curves sampled (800 MB of doubles)

// ---- Tokens --------------------------------------------------------------------------------

struct Token {
  std::string text;  // a word, or one of ; { }
  int line = 0, column = 0;
};

std::vector<Token> tokenize(const std::string& text) {
  std::vector<Token> tokens;
  int line = 1, column = 1;
  size_t i = 0;
  const size_t n = text.size();
  while (i < n) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      column = 1;
      ++i;
      continue;
    }
    if (c == ' ' || c == '\t' || c == '\r') {
      ++i;
      ++column;
      continue;
    }
    if ((c == '/' && i + 1 < n && text[i + 1] == '/') || c == '#') {  // both comment the line
      while (i < n && text[i] != '\n') ++i;
      continue;
    }
    if (c == ';' || c == '{' || c == '}') {
      tokens.push_back({std::string(1, c), line, column});
      ++i;
      ++column;
      continue;
    }
    const size_t start = i;
    const int start_column = column;
    while (i < n) {
      const char d = text[i];
      if (d == ' ' || d == '\t' || d == '\r' || d == '\n' || d == ';' || d == '{' || d == '}')
        break;
      if ((d == '/' && i + 1 < n && text[i + 1] == '/') || d == '#') break;
      ++i;
      ++column;
    }
    tokens.push_back({text.substr(start, i - start), line, start_column});
  }
  return tokens;
}

// A statement: words up to a terminator (';', '{' or '}'; '}' alone is a statement of no words).
struct Statement {
  std::vector<Token> words;
  Token end;     // the terminator; text empty at the end of the file
  int line = 0;  // line of the first token
};

class Parser {
 public:
  Parser(std::vector<Token> tokens, std::string file)
      : tokens_(std::move(tokens)), file_(std::move(file)) {}

  bool at_end() const { return pos_ >= tokens_.size(); }

  Statement next() {
    Statement s;
    s.line = at_end() ? last_line() : tokens_[pos_].line;
    while (!at_end()) {
      const Token& t = tokens_[pos_++];
      if (t.text == ";" || t.text == "{" || t.text == "}") {
        s.end = t;
        return s;
      }
      s.words.push_back(t);
    }
    return s;  // end.text empty: the file ended
  }
  Statement peek() {
    const size_t saved = pos_;
    Statement s = next();
    pos_ = saved;
    return s;
  }

  int last_line() const { return tokens_.empty() ? 0 : tokens_.back().line; }
  const std::string& file() const { return file_; }

  [[noreturn]] void fail(int line, int column, const std::string& message) const {
    throw InputError(file_, line, column, message);
  }

 private:
  std::vector<Token> tokens_;
  size_t pos_ = 0;
  std::string file_;
};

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

// ---- Curves ------------------------------------------------------------------------------

void AnimCurve::prepare() {
  const int n = static_cast<int>(keys.size());
  in_x.assign(n, 1.0);
  in_y.assign(n, 0.0);
  out_x.assign(n, 1.0);
  out_y.assign(n, 0.0);
  for (int i = 0; i < n; ++i) {
    const AnimKey& k = keys[i];
    const bool has_prev = i > 0, has_next = i + 1 < n;
    const double t = k.time, v = k.value;
    const double tp = has_prev ? keys[i - 1].time : t, vp = has_prev ? keys[i - 1].value : v;
    const double tn = has_next ? keys[i + 1].time : t, vn = has_next ? keys[i + 1].value : v;
    const double dt_in = has_prev ? t - tp : (has_next ? tn - t : 1.0);
    const double dt_out = has_next ? tn - t : (has_prev ? t - tp : 1.0);
    const double slope_prev = has_prev ? (v - vp) / (t - tp) : 0.0;
    const double slope_next = has_next ? (vn - v) / (tn - t) : 0.0;
    double spline = 0;
    if (has_prev && has_next) {
      spline = (vn - vp) / (tn - tp);
    } else if (has_next) {
      spline = slope_next;
    } else if (has_prev) {
      spline = slope_prev;
    }
    const bool end_key = !has_prev || !has_next;
    const bool extreme = !end_key && (vp - v) * (vn - v) >= 0;

    // side: -1 for the in tangent, +1 for the out tangent. Returns the slope; `fixed_vector` is
    // set for weighted fixed tangents (x, y given directly).
    auto slope_of = [&](AnimTangent type, int side, double angle) -> double {
      switch (type) {
        case AnimTangent::kLinear:
          if (side < 0) return has_prev ? slope_prev : slope_next;
          return has_next ? slope_next : slope_prev;
        case AnimTangent::kFlat:
        case AnimTangent::kStep:
        case AnimTangent::kStepNext:
          return 0.0;
        case AnimTangent::kFixed: {
          const double s = std::tan(angle * kPi / 180.0);
          return std::clamp(s, -kMaxSlope, kMaxSlope);
        }
        case AnimTangent::kSpline:
          return spline;
        case AnimTangent::kClamped:
          if ((has_prev && std::abs(vp - v) <= kClampedTolerance) ||
              (has_next && std::abs(vn - v) <= kClampedTolerance))
            return 0.0;
          return spline;
        case AnimTangent::kPlateau: {
          if (end_key || extreme) return 0.0;
          // The spline tangent's control point one third of the way to a neighbour must not go
          // past that neighbour's value; when the other side is gentler, its slope sets the limit.
          if (side < 0) {
            double py = vp - v;
            const double ny = vn - v;
            const double cpy = -spline * (t - tp) / 3.0;
            if (std::abs(ny) / (tn - t) < std::abs(py) / (t - tp)) py = -ny * (t - tp) / (tn - t);
            if ((py >= 0 && cpy > py) || (py <= 0 && cpy < py)) return 0.0;
          } else {
            const double py = vp - v;
            double ny = vn - v;
            const double cpy = spline * (tn - t) / 3.0;
            if (std::abs(py) / (t - tp) < std::abs(ny) / (tn - t)) ny = -py * (tn - t) / (t - tp);
            if ((ny >= 0 && cpy > ny) || (ny <= 0 && cpy < ny)) return 0.0;
          }
          return spline;
        }
        case AnimTangent::kAuto: {
          if (end_key) return 0.0;
          const double in_limit = 3.0 * slope_prev, out_limit = 3.0 * slope_next;
          if (vp <= v && v < vn) {
            return std::min(std::clamp(spline, 0.0, in_limit), std::clamp(spline, 0.0, out_limit));
          }
          if (vp > v && v > vn) {
            return std::max(std::clamp(spline, in_limit, 0.0), std::clamp(spline, out_limit, 0.0));
          }
          return 0.0;
        }
      }
      return 0.0;
    };

    if (weighted && k.in == AnimTangent::kFixed) {
      const double a = k.in_angle * kPi / 180.0;
      in_x[i] = std::max(k.in_weight * std::cos(a), 1e-9);
      in_y[i] = k.in_weight * std::sin(a);
    } else {
      in_x[i] = dt_in;
      in_y[i] = slope_of(k.in, -1, k.in_angle) * dt_in;
    }
    if (weighted && k.out == AnimTangent::kFixed) {
      const double a = k.out_angle * kPi / 180.0;
      out_x[i] = std::max(k.out_weight * std::cos(a), 1e-9);
      out_y[i] = k.out_weight * std::sin(a);
    } else {
      out_x[i] = dt_out;
      out_y[i] = slope_of(k.out, +1, k.out_angle) * dt_out;
    }
  }
}

double AnimCurve::evaluate(double time) const {
  const int n = static_cast<int>(keys.size());
  const double t_first = keys.front().time, t_last = keys.back().time;
  const double v_first = keys.front().value, v_last = keys.back().value;
  const double period = t_last - t_first;
  double offset = 0;
  if (time < t_first || time > t_last) {
    const bool before = time < t_first;
    const AnimInfinity mode = before ? pre : post;
    if (mode == AnimInfinity::kConstant || period <= 0) return before ? v_first : v_last;
    if (mode == AnimInfinity::kLinear) {
      return before ? v_first - (in_y.front() / in_x.front()) * (t_first - time)
                    : v_last + (out_y.back() / out_x.back()) * (time - t_last);
    }
    const double cycles = std::floor((time - t_first) / period);
    double local = time - t_first - cycles * period;  // in [0, period)
    if (mode == AnimInfinity::kOscillate && static_cast<int64_t>(cycles) % 2 != 0) {
      local = period - local;
    }
    if (mode == AnimInfinity::kCycleRelative) offset = cycles * (v_last - v_first);
    time = t_first + local;
  }
  // The segment [i, i+1] holding `time`.
  const auto it = std::upper_bound(keys.begin(), keys.end(), time,
                                   [](double x, const AnimKey& k) { return x < k.time; });
  const int i1 = static_cast<int>(it - keys.begin());
  if (i1 == 0) return keys[0].value + offset;
  const int i0 = i1 - 1;
  const AnimKey& k0 = keys[i0];
  if (time == k0.time || i1 == n) return k0.value + offset;
  const AnimKey& k1 = keys[i1];
  if (k0.out == AnimTangent::kStep) return k0.value + offset;
  if (k0.out == AnimTangent::kStepNext) return k1.value + offset;
  const double t0 = k0.time, t1 = k1.time, h = t1 - t0;
  const double v0 = k0.value, v1 = k1.value;
  if (!weighted) {
    const double m0 = out_y[i0] / out_x[i0], m1 = in_y[i1] / in_x[i1];
    const double s = (time - t0) / h, s2 = s * s, s3 = s2 * s;
    const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s;
    const double h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
    return h00 * v0 + h10 * h * m0 + h01 * v1 + h11 * h * m1 + offset;
  }
  // Weighted: a Bezier in (time, value); x(u) is monotone once the control times stay inside the
  // segment, so u is found by bisection.
  const double x1 = std::clamp(t0 + out_x[i0] / 3.0, t0, t1);
  const double x2 = std::clamp(t1 - in_x[i1] / 3.0, t0, t1);
  const double y1 = v0 + out_y[i0] / 3.0, y2 = v1 - in_y[i1] / 3.0;
  auto bez = [](double a, double b, double c, double d, double u) {
    const double w = 1 - u;
    return w * w * w * a + 3 * w * w * u * b + 3 * w * u * u * c + u * u * u * d;
  };
  double lo = 0, hi = 1;
  for (int iter = 0; iter < 64; ++iter) {
    const double mid = 0.5 * (lo + hi);
    (bez(t0, x1, x2, t1, mid) < time ? lo : hi) = mid;
  }
  return bez(v0, y1, y2, v1, 0.5 * (lo + hi)) + offset;
}

int AnimFile::num_keys() const {
  int n = 0;
  for (const AnimCurve& c : curves) n += static_cast<int>(c.keys.size());
  return n;
}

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
