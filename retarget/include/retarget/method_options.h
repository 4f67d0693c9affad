#pragma once
// The one parser of a method's options, for every front door: a flag (`rigmap retarget --alpha
// 0.5`), a job key (`"options": {"alpha": 0.5}`) and a Python keyword (`rigmap.fit(...,
// alpha=0.5)`) each hand their values to set_method_option, which knows every key, its type and
// its range, and says what it expected in the door's own words (`--alpha`, `methods[0].options.
// alpha`, `alpha`).

#include <string>
#include <variant>
#include <vector>

#include "retarget/fit_track.h"

namespace retarget {

// A value as a front door has it: a JSON or Python number (integral or not), or text. A flag's
// text is a number or a word, as the command line gives it (MethodOptionValue::from_text).
struct MethodOptionValue {
  std::variant<long long, double, std::string> value;
  bool from_text = false;  // a flag: "0.5" reads as a number
  bool verbatim = false;   // neither a number nor text (true, null, a list): shown as written

  static MethodOptionValue integer(long long v) { return {v}; }
  static MethodOptionValue number(double v) { return {v}; }
  static MethodOptionValue word(std::string v) { return {std::move(v)}; }
  static MethodOptionValue text(std::string v) { return {std::move(v), true}; }
  static MethodOptionValue other(std::string written) { return {std::move(written), false, true}; }
  std::string shown() const;  // the value as the user wrote it, for messages
};

// What a method's options set: the fit (FitSpec: the contract method's options, select) and the
// smoothing applied to the track it writes.
struct MethodSettings {
  FitSpec spec;
  double smooth_seconds = 0.0;
};

// Every key, in the order the help texts list them: neighbors alpha beta gamma degree coef0 C
// epsilon tol landmarks select smooth.
const std::vector<std::string>& method_option_keys();

// The settings of `method` ("auto", "mapping" or one of method_names()) before any option: the
// contract method's defaults. Throws InputError(where) for a name that is neither.
MethodSettings method_settings(const std::string& method, const std::string& where = "method");

// Sets `key` from `value`. `where` names the key as the user wrote it (e.g.
// "methods[0].options.alpha" or "--alpha"). Throws InputError(where, "...expected ...") for an
// unknown key, a wrong type (an integer key takes integers only: 1.5 is refused) or a value out of
// range (alpha > 0, beta >= 0, gamma > 0 or "scale", neighbors >= 1, degree >= 1, C > 0,
// epsilon >= 0, tol > 0, landmarks >= 1, select "loo" or "none", smooth >= 0 seconds).
void set_method_option(MethodSettings& settings, const std::string& key,
                       const MethodOptionValue& value, const std::string& where);

}  // namespace retarget
