// rigmap.suggest, fit, Model (apply, save, load), builtin_artist_pose: the steps of `rigmap
// suggest`, `retarget` and `apply` (retarget/fit_track.h), so the same inputs give the same bits.
#include <algorithm>
#include <optional>
#include <utility>

#include "bindings.h"
#include "retarget/fit_track.h"
#include "retarget/labelled_frames.h"
#include "retarget/method_options.h"
#include "retarget/model_io.h"
#include "retarget/suggest.h"
#include "retarget/suggest_strategies.h"
#include "retarget/tracks.h"
#include "rig/builtin_performance.h"
#include "rig/sequence_source.h"
#include "sequence/error.h"

namespace rigmap_python {

namespace {

std::vector<int> rows_of_frames(const PySequence& s, const std::vector<int64_t>& frames) {
  std::vector<int> rows;
  for (int64_t frame : frames) {
    const int row = s.sequence.row_of_frame(frame);
    if (row < 0) {
      throw retarget::InputError(s.name, "frame " + std::to_string(frame),
                                 "not a frame of the sequence");
    }
    rows.push_back(row);
  }
  return rows;
}

std::vector<int64_t> suggest(const py::object& source_arg, int k, const py::object& examples_arg,
                             const std::string& strategy) {
  const auto source = source_argument(source_arg);
  std::shared_ptr<PySequence> examples;
  if (!examples_arg.is_none()) examples = sequence_argument(examples_arg);
  retarget::SuggestOptions options;
  options.strategy = retarget::parse_strategy(strategy);
  py::gil_scoped_release release;
  const retarget::Sequence& s = source->sequence;
  retarget::check_solver_range(s, source->name);
  std::vector<int> existing;
  if (examples) {
    existing = retarget::labelled_rows(s, examples->sequence, examples->name, source->name, 0);
  }
  std::vector<int64_t> frames;
  for (int row : retarget::suggest_frames(s.values, k, retarget::valid_flags(s), existing, options))
    frames.push_back(s.frames[static_cast<size_t>(row)]);
  return frames;
}

// A keyword's value as retarget's one option parser takes it (retarget/method_options.h).
retarget::MethodOptionValue option_value(const py::handle& value) {
  if (py::isinstance<py::bool_>(value)) {
    return retarget::MethodOptionValue::other(py::str(value).cast<std::string>());
  }
  if (py::isinstance<py::int_>(value)) {
    return retarget::MethodOptionValue::integer(value.cast<long long>());
  }
  if (py::isinstance<py::float_>(value)) {
    return retarget::MethodOptionValue::number(value.cast<double>());
  }
  if (py::isinstance<py::str>(value)) {
    return retarget::MethodOptionValue::word(value.cast<std::string>());
  }
  return retarget::MethodOptionValue::other(py::repr(value).cast<std::string>());
}

PyModel fit(const py::object& source_arg, const py::object& examples_arg, std::string method,
            const py::object& select, const py::object& smooth, const py::object& neutral,
            const py::object& adjust, const py::object& mapping, const py::object& prior,
            const py::kwargs& kwargs) {
  const retarget::AdjustmentSpec adjustments = adjustment_argument(adjust);
  const auto source = source_argument(source_arg);
  // Method mapping needs no examples (the map applied as it is).
  if (examples_arg.is_none() && method != "mapping") {
    throw retarget::InputError("examples", 0, 0,
                               "expected the posed frames (a Sequence or an examples CSV)");
  }
  const std::shared_ptr<PySequence> examples =
      examples_arg.is_none() ? nullptr : examples_argument(examples_arg);
  if (method == "mapping" && mapping.is_none()) {
    throw retarget::InputError("mapping", 0, 0,
                               "method mapping needs its map, expected mapping=\"map.txt\"");
  }
  if (!mapping.is_none() && method != "mapping") {
    throw retarget::InputError("mapping", 0, 0, "the map of method=\"mapping\" (for auto, prior=)");
  }
  if (!prior.is_none() && method != "auto") {
    throw retarget::InputError("prior", 0, 0, "used by method=\"auto\" only");
  }
  // As the command line: select="loo" without a method tunes the contract's default method
  // (rls-lle-rbf). Auto has no hyperparameters to set.
  if (method == "auto" && !select.is_none()) method = "rls-lle-rbf";
  if (method == "auto" && kwargs.size() > 0) {
    throw retarget::InputError("method", 0, 0,
                               "auto takes no hyperparameters: name one of the 18 methods "
                               "(e.g. method=\"rls-lle-rbf\") to set them");
  }
  retarget::MethodSettings settings = retarget::method_settings(method, "method");
  if (!select.is_none())
    retarget::set_method_option(settings, "select", option_value(select), "select");
  retarget::set_method_option(settings, "smooth", option_value(smooth), "smooth");
  const std::vector<std::string>& keys = retarget::method_option_keys();
  for (const auto& item : kwargs) {
    const std::string key = item.first.cast<std::string>();
    if (std::find(keys.begin(), keys.end(), key) == keys.end() || key == "select" ||
        key == "smooth") {  // Python's word for a keyword a function does not take
      throw py::type_error("fit() got an unexpected option '" + key +
                           "' (expected neighbors, alpha, beta, gamma, degree, coef0, C, "
                           "epsilon, tol, landmarks)");
    }
    retarget::set_method_option(settings, key, option_value(item.second), key);
  }
  retarget::FitSpec spec = settings.spec;
  spec.neutral = neutral_argument(neutral);
  spec.adjustments = adjustments;
  const std::string mapping_path = mapping.is_none() ? "" : py::str(mapping).cast<std::string>();
  const std::string prior_path = prior.is_none() ? "" : py::str(prior).cast<std::string>();
  PyModel result;
  std::vector<std::string> warnings;
  {
    py::gil_scoped_release release;  // `rigmap retarget`'s fit (retarget::fit_take)
    if (!mapping_path.empty()) spec.mapping = retarget::read_linear_map(mapping_path);
    if (!prior_path.empty()) spec.prior = retarget::read_linear_map(prior_path);
    const retarget::Sequence& take = source->sequence;
    retarget::TakeFit fit =
        retarget::fit_take(take, source->name, examples ? &examples->sequence : nullptr,
                           examples ? examples->name : std::string(), {}, spec);
    result.model = std::move(fit.fitted.model);
    result.choices = std::move(fit.fitted.choices);
    result.selection = fit.fitted.selection;
    for (int row : fit.rows)
      result.labelled_frames.push_back(take.frames[static_cast<size_t>(row)]);
    warnings = std::move(fit.warnings);
  }
  // What a hand-made map left unbound, as Python's warnings (the command line's stderr lines).
  for (const std::string& line : warnings) {
    if (PyErr_WarnEx(PyExc_UserWarning, line.c_str(), 1) < 0) throw py::error_already_set();
  }
  result.smooth_seconds = settings.smooth_seconds;
  return result;
}

}  // namespace

void bind_retarget(py::module_& m) {
  bind_model(m);
  m.def("fit", &fit, py::arg("source"), py::arg("examples") = py::none(),
        py::arg("method") = "auto", py::arg("select") = py::none(), py::arg("smooth") = 0.0,
        py::arg("neutral") = py::none(), py::arg("adjust") = py::none(),
        py::arg("mapping") = py::none(), py::arg("prior") = py::none(),
        R"(Fits the mapping from a take to rig parameters, as `rigmap retarget` does.

source: the take (a Sequence or a path). examples: the posed frames (a Sequence or an examples
CSV `frame,<param>,...`, rows in any order; None for method "mapping"). method: "auto" (the
default: per output the candidate of least leave-one-out error), "mapping" (the hand-made map
`mapping`, a text or csv file, applied as it is) or one of the 18
"<solver>-<regularizer>-<kernel>". prior: for auto, a hand-made map the fit shrinks toward.
select="loo" picks hyperparameters by leave-one-out. smooth: the RTS smoother's time constant in
seconds for apply() (0 = off). neutral: the take's rest pose ("auto" or a frame number),
recorded in the model for apply(neutral=...) on other takes, as `retarget --neutral`. Keywords
neighbors, alpha, beta, gamma (a number or "scale"), degree, coef0, C, epsilon, tol, landmarks
set a named method's hyperparameters. adjust: the adjustments after the model, saved with it
(`rigmap retarget --adjust`): a dict {output: {"gain", "offset", "min", "max", "curve": [[in,
out], ...]}} or "OUTPUT:KEY=VALUE,..." strings. Releases the
GIL.)");
  m.def("suggest", &suggest, py::arg("source"), py::arg("k") = 12, py::arg("examples") = py::none(),
        py::arg("strategy") = "medoids",
        R"(The k frame numbers to pose next, most useful first, as `rigmap suggest` prints them.

strategy: medoids (the default), farthest, ted or coverage. examples: frames already posed (a
Sequence or a path); the new frames extend that set. Releases the GIL.)");
  m.def(
      "builtin_artist_pose",
      [](const py::object& source_arg, const std::vector<int64_t>& frames) {
        const auto source = source_argument(source_arg);
        const std::vector<int> rows = rows_of_frames(*source, frames);
        auto examples = std::make_shared<PySequence>();
        examples->name = "<builtin:artist>";
        examples->sequence = rig::builtin_artist_pose(source->sequence, rows);
        return examples;
      },
      py::arg("source"), py::arg("frames"),
      R"(The characters' control values (builtin:ict-character's and builtin:character's:
mouth_open, smile, brows, blink_L, blink_R, eyes_x, eyes_y, pucker) at these frames of an ARKit
take, posed by the built-in artist (`rigmap suggest --pose-to`): an examples Sequence, frames in
increasing order.)");
}

}  // namespace rigmap_python
