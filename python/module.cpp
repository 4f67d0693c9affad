// PYBIND11_MODULE(rigmap): the module docstring (what help(rigmap) shows first), the exceptions
// (rigmap's error hierarchy as Python classes) and the parts in bind_*().
#include <Python.h>

#include <exception>
#include <stdexcept>

#include "base/error.h"
#include "bindings.h"
#include "pipeline/global.h"

namespace rigmap_python {
namespace {

const char* const kModuleDoc =
    R"(rigmap: facial performance retargeting and headless rendering, from Python.

The same libraries as the `rigmap` command, with NumPy arrays in and out. Bad input raises
rigmap.InputError (file, line, column, where); a stage that fails raises rigmap.StageError.
Long calls (fit, suggest, solve, render, run_job) release the GIL.

Sequences (a take, a parameter track, examples): N frames x C named channels.

    take = rigmap.read_sequence("take.csv")        # generic CSV, Live Link Face CSV, Maya .anim
    take.values            # N x C float64, a view of the sequence's own memory (no copy)
    take.channels, take.frames, take.valid, take.fps
    rigmap.Sequence(values, channels, frames=None, valid=None, fps=30).write("out.anim", node="face")
    rigmap.read_sequence("builtin:performance")    # the built-in take (8 s, 22 ARKit channels)

Retargeting: which frames to pose, fit, apply.

    frames = rigmap.suggest(take, k=10)            # the frames to pose, most useful first
    examples = rigmap.builtin_artist_pose(take, frames)   # or read the artist's examples.csv
    model = rigmap.fit(take, examples)             # method "auto" (the default) or one of the 18
    track = model.apply(take)                      # a Sequence: frames x rig parameters
    model.save("model.json"); model = rigmap.load_model("model.json")

Rigs: any rig spec (builtin:ict-character, builtin:ict-actor, builtin:actor, builtin:character, *.rig.json, an OBJ folder, .glb/.gltf).

    face = rigmap.load_rig("builtin:ict-character")
    face.parameter_names, face.parameter_min, face.parameter_max, face.parameter_defaults
    vertices, normals = face.evaluate({"smile": 0.8})     # V x 3 float32 each
    params = face.bind(track)                      # frames x parameters, by channel name
    fit = face.solve(target_vertices)              # the rig-space solve: parameters, residuals

Rendering, offscreen (OSMesa by default, no display), as `rigmap render` / `compare` draw:

    image = rigmap.render(face, {"smile": 0.8}, size=(256, 256))   # H x W x 3 uint8
    cmp = rigmap.Comparison([("auto", face, track)], source=take, plot=["mouth_open"])
    image = cmp.render(cmp.frames[0])

Jobs: rigmap.run_job("job.json", out_dir, progress=lambda stage, done, total: ...).

docs/python.md has the whole tour, a Blender and a Maya example.)";

// A Python exception class rigmap.NAME deriving from `base`, with a docstring. The module holds
// it; the handle returned is kept for the module's life (never released at exit).
py::handle exception_class(py::module_& m, const char* name, PyObject* base, const char* doc) {
  const std::string qualified = std::string("rigmap.") + name;
  PyObject* type = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, base, nullptr);
  if (!type) throw py::error_already_set();
  py::object object = py::reinterpret_steal<py::object>(type);
  m.attr(name) = object;
  return object.release();
}

// Raises `type(message)` with the given attributes set on the instance.
void raise(py::handle type, const char* message, const py::dict& attributes = {}) {
  py::object instance = type(message);
  for (const auto& item : attributes) py::setattr(instance, item.first, item.second);
  PyErr_SetObject(type.ptr(), instance.ptr());
}

}  // namespace
}  // namespace rigmap_python

PYBIND11_MODULE(rigmap, m) {
  using namespace rigmap_python;
  m.doc() = kModuleDoc;
  m.attr("__version__") = RIGMAP_VERSION;

  static py::handle error = exception_class(m, "Error", PyExc_RuntimeError,
                                            "Base of every error rigmap raises on purpose.");
  static py::handle input_error = exception_class(
      m, "InputError", error.ptr(),
      "Bad input: a file, an option value or an argument. The message names the file, the place "
      "in it and what was expected; the attributes `file`, `line`, `column` (1-based, 0 when "
      "they do not apply) and `where` (a JSON key, a frame, a channel) hold them apart. The "
      "command line exits with status 2 on it.");
  static py::handle stage_error = exception_class(
      m, "StageError", error.ptr(),
      "A stage failed for a reason other than bad input (a write, a render, an encode): the "
      "command line's exit status 3.");
  static py::handle difference = exception_class(
      m, "DifferenceFound", error.ptr(),
      "A job's check found frames or tracks that differ beyond its thresholds (exit status 4).");

  py::register_exception_translator([](std::exception_ptr pointer) {
    try {
      if (pointer) std::rethrow_exception(pointer);
    } catch (const rigmap::InputError& e) {
      py::dict attributes;
      attributes["file"] = e.file();
      attributes["line"] = e.line();
      attributes["column"] = e.column();
      attributes["where"] = e.where();
      raise(input_error, e.what(), attributes);
    } catch (const rigmap::StageError& e) {
      raise(stage_error, e.what());
    } catch (const rigmap::Error& e) {
      raise(error, e.what());
    } catch (const pipeline::DifferenceFound& e) {
      raise(difference, e.what());
    }
  });

  bind_sequences(m);
  bind_retarget(m);
  bind_rigs(m);
  bind_render(m);
  bind_jobs(m);
}
