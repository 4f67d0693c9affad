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
            const py::kwargs& kwargs) {
  const auto source = source_argument(source_arg);
  const std::shared_ptr<PySequence> examples = examples_argument(examples_arg);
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
  PyModel result;
  {
    py::gil_scoped_release release;  // the steps of `rigmap retarget` (cli/cmd_retarget.cpp)
    const retarget::Sequence& take = source->sequence;
    const retarget::Sequence& labels = examples->sequence;
    retarget::check_solver_range(take, source->name);
    retarget::check_solver_range(labels, examples->name);
    if (take.num_channels() < 1 || take.num_frames() < 1) {
      throw retarget::InputError(source->name, 0, 0, "found no frames or no channels");
    }
    const std::vector<int> rows =
        retarget::labelled_rows(take, labels, examples->name, source->name);
    retarget::FittedMethod fitted =
        retarget::fit_method(take, rows, labels.values, labels.channels, spec);
    result.model = std::move(fitted.model);
    result.choices = std::move(fitted.choices);
    result.selection = fitted.selection;
    for (int row : rows) result.labelled_frames.push_back(take.frames[static_cast<size_t>(row)]);
  }
  result.smooth_seconds = settings.smooth_seconds;
  return result;
}

}  // namespace

void bind_retarget(py::module_& m) {
  bind_model(m);
  m.def("fit", &fit, py::arg("source"), py::arg("examples"), py::arg("method") = "auto",
        py::arg("select") = py::none(), py::arg("smooth") = 0.0, py::arg("neutral") = py::none(),
        R"(Fits the mapping from a take to rig parameters, as `rigmap retarget` does.

source: the take (a Sequence or a path). examples: the posed frames (a Sequence or an examples
CSV `frame,<param>,...`, rows in any order). method: "auto" (the default: per output the
candidate of least leave-one-out error) or one of the 18 "<solver>-<regularizer>-<kernel>".
select="loo" picks hyperparameters by leave-one-out. smooth: the RTS smoother's time constant in
seconds for apply() (0 = off). neutral: the take's rest pose ("auto" or a frame number),
recorded in the model for apply(neutral=...) on other takes, as `retarget --neutral`. Keywords
neighbors, alpha, beta, gamma (a number or "scale"), degree, coef0, C, epsilon, tol, landmarks
set a named method's hyperparameters. Releases the GIL.)");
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
