#include "retarget/method_options.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "retarget/method.h"
#include "sequence/error.h"

namespace retarget {

namespace {

enum class Kind { kInteger, kPositive, kNonNegative, kFinite, kGamma, kSelect };

struct Key {
  const char* name;
  Kind kind;
};

const Key kKeys[] = {
    {"neighbors", Kind::kInteger}, {"alpha", Kind::kPositive},      {"beta", Kind::kNonNegative},
    {"gamma", Kind::kGamma},       {"degree", Kind::kInteger},      {"coef0", Kind::kFinite},
    {"C", Kind::kPositive},        {"epsilon", Kind::kNonNegative}, {"tol", Kind::kPositive},
    {"landmarks", Kind::kInteger}, {"select", Kind::kSelect},       {"smooth", Kind::kNonNegative}};

[[noreturn]] void refuse(const std::string& where, const MethodOptionValue& value,
                         const std::string& expected) {
  throw InputError("", where, "expected " + expected + ", found " + value.shown());
}

// A number from a door: JSON and Python numbers as they are, a flag's text when all of it reads
// as one. Sets `integral` when the value is a whole number given as an integer (or as text).
bool number_of(const MethodOptionValue& value, double& out, bool& integral) {
  if (const long long* i = std::get_if<long long>(&value.value)) {
    out = static_cast<double>(*i);
    integral = true;
    return true;
  }
  if (const double* d = std::get_if<double>(&value.value)) {
    out = *d;
    integral = false;
    return true;
  }
  const std::string& text = std::get<std::string>(value.value);
  if (!value.from_text || value.verbatim || text.empty()) return false;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size()) return false;
  out = v;
  integral =
      std::isfinite(v) && v == std::floor(v) && text.find_first_of(".eE") == std::string::npos;
  return true;
}

}  // namespace

std::string MethodOptionValue::shown() const {
  if (const long long* i = std::get_if<long long>(&value)) return std::to_string(*i);
  if (const double* d = std::get_if<double>(&value)) {
    char buffer[32];  // the shortest of %.15g and %.17g that reads back as the value
    std::snprintf(buffer, sizeof buffer, "%.15g", *d);
    if (std::strtod(buffer, nullptr) != *d) std::snprintf(buffer, sizeof buffer, "%.17g", *d);
    return buffer;
  }
  const std::string& s = std::get<std::string>(value);
  if (verbatim) return s;
  return from_text ? "'" + s + "'" : "\"" + s + "\"";
}

const std::vector<std::string>& method_option_keys() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> k;
    for (const Key& key : kKeys) k.push_back(key.name);
    return k;
  }();
  return keys;
}

MethodSettings method_settings(const std::string& method, const std::string& where) {
  MethodSettings settings;
  settings.spec.method = method;
  if (method != "auto" && method != "mapping") {
    try {
      settings.spec.options = parse_method(method);
    } catch (const InputError& e) {
      // "--solver: unknown solver 'svm', expected rls or svr": the part that says which.
      const std::string inner = e.what();
      const size_t unknown = inner.find("unknown ");
      throw InputError("", where,
                       "'" + method + "' is not a method (" +
                           (unknown == std::string::npos ? "" : inner.substr(unknown) + "; ") +
                           "expected auto, mapping or <solver>-<regularizer>-<kernel>, e.g. "
                           "svr-lle-rbf)");
    }
  }
  return settings;
}

void set_method_option(MethodSettings& settings, const std::string& key,
                       const MethodOptionValue& value, const std::string& where) {
  const Key* found = nullptr;
  for (const Key& k : kKeys) found = key == k.name ? &k : found;
  if (!found) {
    std::string known;
    for (const Key& k : kKeys) known += std::string(known.empty() ? "" : ", ") + k.name;
    throw InputError("", where, "unknown option (expected one of " + known + ")");
  }
  MethodOptions& o = settings.spec.options;
  if (found->kind == Kind::kSelect) {
    const std::string* word = value.verbatim ? nullptr : std::get_if<std::string>(&value.value);
    if (!word || (*word != "loo" && *word != "none")) refuse(where, value, "\"loo\" or \"none\"");
    settings.spec.select_loo = *word == "loo";
    return;
  }
  if (found->kind == Kind::kGamma) {
    const std::string* word = value.verbatim ? nullptr : std::get_if<std::string>(&value.value);
    if (word && *word == "scale") {
      o.gamma = 0.0;  // 1 / (D var(X)) at fit time
      return;
    }
  }
  double v = 0;
  bool integral = false;
  if (!number_of(value, v, integral)) {
    refuse(where, value, found->kind == Kind::kGamma ? "a number > 0 or \"scale\"" : "a number");
  }
  if (!std::isfinite(v)) refuse(where, value, "a finite number");
  switch (found->kind) {
    case Kind::kInteger:
      if (!integral || v < 1 || v > std::numeric_limits<int>::max()) {
        refuse(where, value, "an integer >= 1");
      }
      break;
    case Kind::kPositive:
    case Kind::kGamma:
      if (!(v > 0)) {
        refuse(where, value,
               found->kind == Kind::kGamma ? "a number > 0 or \"scale\"" : "a number > 0");
      }
      break;
    case Kind::kNonNegative:
      if (!(v >= 0)) refuse(where, value, key == "smooth" ? "seconds >= 0" : "a number >= 0");
      break;
    case Kind::kFinite:
    case Kind::kSelect:
      break;
  }
  const std::string& k = key;
  if (k == "neighbors") o.neighbors = static_cast<int>(v);
  if (k == "alpha") o.alpha = v;
  if (k == "beta") o.beta = v;
  if (k == "gamma") o.gamma = v;
  if (k == "degree") o.degree = static_cast<int>(v);
  if (k == "coef0") o.coef0 = v;
  if (k == "C") o.C = v;
  if (k == "epsilon") o.epsilon = v;
  if (k == "tol") o.tol = v;
  if (k == "landmarks") o.landmarks = static_cast<int>(v);
  if (k == "smooth") settings.smooth_seconds = v;
}

}  // namespace retarget
