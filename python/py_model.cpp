// rigmap.Model and load_model: a fitted mapping applied, saved and loaded as `rigmap apply` and
// `rigmap retarget --model-out` do (retarget/fit_track.h, retarget/model_io.h).
#include <utility>

#include "bindings.h"
#include "retarget/fit_track.h"
#include "retarget/model_io.h"
#include "retarget/neutral.h"
#include "retarget/tracks.h"
#include "sequence/error.h"

namespace rigmap_python {

// The notes `rigmap retarget --model-out` writes beside the model.
retarget::ModelFileNotes notes_of(const PyModel& m) {
  retarget::FittedMethod fitted;  // model_notes reads only what was chosen
  fitted.choices = m.choices;
  fitted.selection = m.selection;
  return retarget::model_notes(fitted, m.smooth_seconds);
}

retarget::NeutralSpec neutral_argument(const py::object& value) {
  if (value.is_none()) return {};
  if (py::isinstance<py::str>(value)) {
    return retarget::parse_neutral(value.cast<std::string>(), "neutral");
  }
  if (py::isinstance<py::int_>(value) && !py::isinstance<py::bool_>(value)) {
    return retarget::parse_neutral(py::str(value).cast<std::string>(), "neutral");
  }
  throw retarget::InputError("", "neutral",
                             "expected \"auto\" or a frame number (an integer >= 0), found " +
                                 py::repr(value).cast<std::string>());
}

retarget::AdjustmentSpec adjustment_argument(const py::object& value) {
  retarget::AdjustmentSpec spec;
  if (value.is_none()) return spec;
  if (py::isinstance<py::dict>(value)) {
    std::string text;
    try {
      text = py::module_::import("json").attr("dumps")(value).cast<std::string>();
    } catch (const py::error_already_set& e) {
      throw retarget::InputError("adjust", 0, 0,
                                 std::string("expected numbers and lists only: ") + e.what());
    }
    return retarget::parse_adjustments_json(text, "", "adjust", false);
  }
  if (py::isinstance<py::str>(value)) {
    return retarget::parse_adjust_flag(value.cast<std::string>(), "adjust");
  }
  if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    for (const py::handle item : value) {
      if (!py::isinstance<py::str>(item)) {
        throw retarget::InputError("adjust", 0, 0,
                                   "expected \"OUTPUT:KEY=VALUE,...\" strings in the list, found " +
                                       py::repr(item).cast<std::string>());
      }
      spec.append(retarget::parse_adjust_flag(item.cast<std::string>(), "adjust"));
    }
    return spec;
  }
  throw retarget::InputError("adjust", 0, 0,
                             "expected a dict {output: {gain, offset, min, max, curve}}, a str "
                             "\"OUTPUT:KEY=VALUE,...\" or a list of them, found " +
                                 py::repr(value).cast<std::string>());
}

namespace {}  // namespace

void bind_model(py::module_& m) {
  py::class_<PyModel> model(m, "Model",
                            R"(A fitted mapping from a take's channels to rig parameters.

What rigmap.fit() returns and rigmap.load_model() reads: apply() needs no refit, and frames seen
at fit time get exactly the fit's result. save() writes the file `rigmap retarget --model-out`
writes (the same bytes for the same inputs); `rigmap apply --model` reads it.)");
  model.def(
      "apply",
      [](const PyModel& self, const py::object& source_arg, const py::object& smooth,
         const py::object& neutral_arg, const py::object& adjust) {
        const retarget::AdjustmentSpec spec = adjustment_argument(adjust);
        const std::vector<std::string> channels = self.model.output_names();
        retarget::Model model = self.model;
        if (!spec.empty()) {
          model.adjustments = retarget::bind_adjustments(spec, channels, model.adjustments);
        }
        const auto source = source_argument(source_arg);
        const retarget::NeutralSpec neutral = neutral_argument(neutral_arg);
        const double seconds = smooth.is_none() ? self.smooth_seconds : smooth.cast<double>();
        if (!(seconds >= 0)) throw retarget::InputError("smooth", 0, 0, "expected seconds >= 0");
        auto track = std::make_shared<PySequence>();
        track->name = "<track>";
        py::gil_scoped_release release;
        const retarget::Sequence& take = source->sequence;
        retarget::check_solver_range(take, source->name);
        const Eigen::MatrixXd X = retarget::calibrated_inputs(
            model, retarget::model_inputs(model, take, source->name), take, neutral, source->name);
        track->sequence = retarget::output_track(
            take, retarget::apply_to_track(model, X, take, seconds), channels);
        return track;
      },
      py::arg("source"), py::arg("smooth") = py::none(), py::arg("neutral") = py::none(),
      py::arg("adjust") = py::none(),
      R"(The rig-parameter track of a take (a Sequence or a path), as `rigmap apply` writes it:
the model's channels taken by name, frames where tracking was lost given the nearest valid
frame's result, smoothed with `smooth` seconds (default: what the model was fitted with).
neutral: the take's rest pose ("auto" or a frame number), calibrated onto the neutral the model
recorded (fit(neutral=...)), as `rigmap apply --neutral` does.
adjust: adjustments laid over the model's key by key, as `rigmap apply --adjust` (a dict
{output: {"gain", "offset", "min", "max", "curve"}}, or "OUTPUT:KEY=VALUE,..." strings).)");
  model.def(
      "predict",
      [](const PyModel& self, const Eigen::MatrixXd& X) {
        if (X.cols() != self.model.input_dim()) {
          throw py::value_error("X has " + std::to_string(X.cols()) + " columns, the model " +
                                std::to_string(self.model.input_dim()) + " inputs");
        }
        py::gil_scoped_release release;
        return Eigen::MatrixXd(self.model.apply(X));
      },
      py::arg("X"),
      "N x D inputs (the model's channel order) -> N x n outputs; no filling, no smoothing.");
  model.def(
      "save",
      [](const PyModel& self, const Path& path) {
        retarget::save_model(self.model, path, notes_of(self));
      },
      py::arg("path"),
      "Writes the model JSON atomically (what `rigmap retarget --model-out` writes).");
  model.def(
      "to_json",
      [](const PyModel& self) { return retarget::model_to_json_text(self.model, notes_of(self)); },
      "The model file's text.");
  model.def_property_readonly(
      "method", [](const PyModel& self) { return self.model.method(); },
      "\"auto\" or the contract method's name, e.g. \"rls-lle-rbf\".");
  model.def_property_readonly(
      "description",
      [](const PyModel& self) {
        return self.model.is_auto() ? std::string("auto")
                                    : retarget::describe_method_options(self.model.options);
      },
      "The method and its hyperparameters, as `rigmap retarget` prints them.");
  model.def_property_readonly("input_channels",
                              [](const PyModel& self) { return self.model.input_channels; });
  model.def_property_readonly("output_channels",
                              [](const PyModel& self) { return self.model.output_channels; });
  model.def_property_readonly("input_dim",
                              [](const PyModel& self) { return self.model.input_dim(); });
  model.def_property_readonly("output_dim",
                              [](const PyModel& self) { return self.model.output_dim(); });
  model.def_property_readonly(
      "neutral",
      [](const PyModel& self) -> py::object {
        if (self.model.neutral.size() == 0) return py::none();
        return py::cast(std::vector<double>(self.model.neutral.data(),
                                            self.model.neutral.data() + self.model.neutral.size()));
      },
      "The fit take's neutral (one value per input channel), or None when not recorded.");
  model.def_property_readonly("num_labels",
                              [](const PyModel& self) { return self.model.num_labels; });
  model.def_property_readonly("fit_frames",
                              [](const PyModel& self) { return self.model.fit_frames; });
  model.def_property_readonly(
      "adjustments",
      [](const PyModel& self) {
        py::dict d;
        const std::vector<std::string> names = self.model.output_names();
        for (size_t j = 0; j < self.model.adjustments.size(); ++j) {
          const retarget::OutputAdjustment& a = self.model.adjustments[j];
          if (a.is_identity()) continue;
          py::list curve;
          for (const retarget::CurvePoint& p : a.curve)
            curve.append(py::make_tuple(p.input, p.output));
          py::dict o;
          o["gain"] = a.gain, o["offset"] = a.offset, o["min"] = a.min, o["max"] = a.max;
          o["curve"] = curve;
          d[py::str(names[j])] = o;
        }
        return d;
      },
      "The adjustments after the model, {output: {gain, offset, min, max, curve}} (min/max "
      "+-inf when unbounded); only the outputs that have one.");
  model.def_readonly("smooth_seconds", &PyModel::smooth_seconds,
                     "The smoothing (seconds) apply() uses by default.");
  model.def_readonly("labelled_frames", &PyModel::labelled_frames,
                     "The source frames the fit was labelled on (empty for a loaded model).");
  model.def_property_readonly(
      "choices",
      [](const PyModel& self) {
        py::list list;
        for (const auto& c : self.choices) list.append(py::make_tuple(c.candidate, c.loo_mse));
        return list;
      },
      "Method auto: (candidate, LOO mse) per output, as `rigmap retarget` prints them.");
  model.def_property_readonly(
      "selection",
      [](const PyModel& self) -> py::object {
        if (!self.selection) return py::none();
        py::dict d;
        d["loo_mse"] = self.selection->loo_mse;
        d["candidates"] = self.selection->candidates;
        if (self.selection->chosen) {
          const auto& o = *self.selection->chosen;
          d["alpha"] = o.alpha, d["beta"] = o.beta, d["gamma"] = o.gamma, d["C"] = o.C,
          d["epsilon"] = o.epsilon;
        }
        return std::move(d);
      },
      "select=\"loo\": the leave-one-out error, the grid size and the chosen values; else None.");
  model.def("__repr__", [](const PyModel& self) {
    return "<rigmap.Model " + self.model.method() + ": " + std::to_string(self.model.input_dim()) +
           " -> " + std::to_string(self.model.output_dim()) + " channels>";
  });

  m.def(
      "load_model",
      [](const Path& path) {
        PyModel result;
        {
          py::gil_scoped_release release;
          result.model = retarget::load_model(path);
        }
        result.smooth_seconds = retarget::model_smooth_seconds(path);
        return result;
      },
      py::arg("path"),
      "Reads a model file (rigmap.InputError naming the file and key when bad). The notes "
      "beside the model (auto's choices, a selection record, a caption) are not read back; "
      "its smoothing is.");
}

}  // namespace rigmap_python
