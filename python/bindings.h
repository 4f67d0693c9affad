#pragma once
// The Python module `rigmap` (module.cpp): what its parts share. A front-end like the command
// line: it converts Python values to the libraries' types and back, and calls the libraries.

#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "pipeline/comparison.h"
#include "render/clip.h"
#include "retarget/auto_method.h"
#include "retarget/model.h"
#include "retarget/model_io.h"
#include "retarget/neutral.h"
#include "rig/evaluator.h"
#include "rig/rig.h"
#include "sequence/sequence.h"

namespace rigmap_python {

namespace py = pybind11;

// A file path argument: a str or any os.PathLike (pathlib.Path), as text.
struct Path : std::string {
  Path() = default;
  explicit Path(std::string text) : std::string(std::move(text)) {}
};

// A sequence and the name it goes by in error messages (its file, or "<array>").
struct PySequence {
  retarget::Sequence sequence;
  std::string name;
};

// A fitted model with what was fitted beside it (rigmap.Model).
struct PyModel {
  retarget::Model model;
  std::vector<retarget::AutoChoice> choices;
  std::optional<retarget::SelectionRecord> selection;
  double smooth_seconds = 0.0;
  std::vector<int64_t> labelled_frames;
};

// The notes `rigmap retarget --model-out` writes beside the model (so save() gives its bytes).
retarget::ModelFileNotes notes_of(const PyModel& model);

// An `adjust=` keyword (retarget/adjustments.h): None (none), a dict {output: {"gain", "offset",
// "min", "max", "curve"}}, or a str "OUTPUT:KEY=VALUE,..." as --adjust takes, or a list of them.
// Throws rigmap.InputError naming `adjust` and the key.
retarget::AdjustmentSpec adjustment_argument(const py::object& value);

// A rig (rigmap.Rig): immutable, shared by the panels and tracks that use it.
struct PyRig {
  std::shared_ptr<const rig::Rig> rig;
  std::unique_ptr<rig::Evaluator> evaluator;  // made on first use; held with the GIL
  rig::Evaluator& evaluate_with() {
    if (!evaluator) evaluator = std::make_unique<rig::Evaluator>(*rig);
    return *evaluator;
  }
};
void bind_rig_solve(py::class_<PyRig, std::shared_ptr<PyRig>>& cls);

// A Sequence, or a path / "builtin:performance" to read as the commands read a track (--params,
// --panel, --examples: values as written).
std::shared_ptr<PySequence> sequence_argument(const py::object& value);
// A Sequence, or the path of an examples file read as `--examples` reads it (rows in any order).
std::shared_ptr<PySequence> examples_argument(const py::object& value);
// A Sequence, or a path / "builtin:performance" read as every front door reads a source
// performance (pipeline::default_source_read: scale auto; --source of retarget, apply, suggest).
std::shared_ptr<PySequence> source_argument(const py::object& value);

// The keyword neutral=: None, "auto" or a frame number (an int), as --neutral reads it
// (InputError naming `neutral` and the value otherwise).
retarget::NeutralSpec neutral_argument(const py::object& value);

// A rig: a Rig object, or a spec for rig::load_rig (data_root "" = the command line's default).
std::shared_ptr<const rig::Rig> rig_argument(const py::object& value,
                                             const std::string& data_root = "");

// One parameter vector (#P, the rig's order) from None (the defaults), a sequence of numbers or
// a dict {name: value} over the defaults.
Eigen::VectorXd parameter_argument(const rig::Rig& rig, const py::object& value);

// Panel size (256 or (W, H)), view, camera and look as `rigmap render --size --view --ortho
// --wireframe --look` set them, typed (pipeline::LookOptions; InputError naming the option when
// bad).
pipeline::LookOptions look_of(
    const py::object& size, const std::string& view, bool ortho, bool wireframe,
    const std::string& look = render::look_style_name(render::kDefaultLookStyle));

// H x W x 3 uint8 from an RGBA image (a new array).
py::array_t<uint8_t> rgb_array(int width, int height, const uint8_t* rgba);

void bind_sequences(py::module_& m);
void bind_retarget(py::module_& m);
void bind_model(py::module_& m);
void bind_rigs(py::module_& m);
void bind_render(py::module_& m);
void bind_comparison(py::module_& m);
void bind_jobs(py::module_& m);

}  // namespace rigmap_python

namespace pybind11::detail {
template <>
struct type_caster<rigmap_python::Path> {
  PYBIND11_TYPE_CASTER(rigmap_python::Path, const_name("str | os.PathLike"));
  bool load(handle source, bool) {
    if (!isinstance<str>(source) && !hasattr(source, "__fspath__")) return false;
    const object text = module_::import("os").attr("fspath")(source);
    if (!isinstance<str>(text)) return false;
    value = rigmap_python::Path(text.cast<std::string>());
    return true;
  }
  static handle cast(const rigmap_python::Path& path, return_value_policy, handle) {
    return str(static_cast<const std::string&>(path)).release();
  }
};
}  // namespace pybind11::detail
