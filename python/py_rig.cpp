// rigmap.Rig, load_rig, read_mesh: rigs of any spec, their parameters and ranges, evaluation to
// vertices and normals (rig::Evaluator, as `rigmap pose`), binding a track (rig::bind_track) and
// the rig-space solve (rig/solve.h, as `rigmap solve`).
#include <memory>
#include <mutex>
#include <utility>

#include "bindings.h"
#include "pipeline/global.h"
#include "rig/bind.h"
#include "rig/error.h"
#include "rig/evaluator.h"
#include "rig/mesh_io.h"

namespace rigmap_python {

namespace {

// V x 3 float32 (a new array) of the mesh's positions or vertex normals.
py::array_t<float> points(const rig::TriMesh& mesh, bool normals) {
  const py::ssize_t n = static_cast<py::ssize_t>(mesh.n_vertices());
  py::array_t<float> out({n, py::ssize_t{3}});
  const float* from = normals ? mesh.vertex_normals()->data() : mesh.points()->data();
  std::copy(from, from + 3 * n, out.mutable_data());
  return out;
}

py::array_t<int32_t> triangles(const rig::Mesh& mesh) {
  const rig::TriMesh& m = mesh.trimesh;
  py::array_t<int32_t> out({static_cast<py::ssize_t>(m.n_faces()), py::ssize_t{3}});
  auto view = out.mutable_unchecked<2>();
  for (auto face : m.faces()) {
    int k = 0;
    for (auto vertex : m.fv_range(face)) view(face.idx(), k++) = vertex.idx();
  }
  return out;
}

rig::LoadOptions load_options(const std::string& data_root, const std::string& cache_dir) {
  rig::LoadOptions options;
  options.data_root = pipeline::data_root_or_default(data_root);
  options.cache_dir = cache_dir;
  return options;
}

}  // namespace

std::shared_ptr<const rig::Rig> rig_argument(const py::object& value,
                                             const std::string& data_root) {
  if (py::isinstance<PyRig>(value)) return value.cast<PyRig&>().rig;
  const std::string spec = py::module_::import("os").attr("fspath")(value).cast<std::string>();
  const rig::LoadOptions options = load_options(data_root, "");
  py::gil_scoped_release release;
  return std::make_shared<const rig::Rig>(rig::load_rig(spec, options));
}

Eigen::VectorXd parameter_argument(const rig::Rig& r, const py::object& value) {
  Eigen::VectorXd params = r.default_parameters();
  const auto& names = r.parameter_names();
  if (value.is_none()) return params;
  if (py::isinstance<py::dict>(value)) {
    for (const auto& item : value.cast<py::dict>()) {
      const std::string name = item.first.cast<std::string>();
      const int index = r.parameter_index(name);
      if (index < 0) {
        std::string list;
        for (size_t i = 0; i < names.size() && i < 12; ++i) list += (i ? ", " : "") + names[i];
        throw rig::InputError(
            r.source, "parameter " + name,
            "the rig has no such parameter (it has " + list + (names.size() > 12 ? ", ...)" : ")"));
      }
      params[index] = item.second.cast<double>();
    }
  } else {
    const Eigen::VectorXd given = value.cast<Eigen::VectorXd>();
    if (given.size() != params.size()) {
      throw rig::InputError(r.source, "",
                            "found " + std::to_string(given.size()) +
                                " parameters, expected the rig's " + std::to_string(params.size()));
    }
    params = given;
  }
  if (!params.allFinite()) throw rig::InputError(r.source, "", "a parameter is not finite");
  return params;
}

void bind_rigs(py::module_& m) {
  py::class_<PyRig, std::shared_ptr<PyRig>> cls(
      m, "Rig", R"(A character's rig: a neutral mesh, blendshapes, controls, joints.

Its parameters are the controls (or, for a rig without controls, its shapes' weights), in
`parameter_names` order with `parameter_min`, `parameter_max` and `parameter_defaults`. evaluate()
poses it as `rigmap pose` does (each parameter clamped to its range).)");
  cls.def_property_readonly("name", [](const PyRig& r) { return r.rig->name; });
  cls.def_property_readonly(
      "source", [](const PyRig& r) { return r.rig->source; },
      "The file or builtin spec it was loaded from.");
  cls.def_property_readonly("parameter_names",
                            [](const PyRig& r) { return r.rig->parameter_names(); });
  cls.def_property_readonly("parameter_min", [](const PyRig& r) {
    return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(r.rig->parameter_min().data(),
                                                             r.rig->parameter_min().size()));
  });
  cls.def_property_readonly("parameter_max", [](const PyRig& r) {
    return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(r.rig->parameter_max().data(),
                                                             r.rig->parameter_max().size()));
  });
  cls.def_property_readonly("parameter_defaults",
                            [](const PyRig& r) { return r.rig->default_parameters(); });
  cls.def_property_readonly(
      "ranges",
      [](const PyRig& r) {
        py::dict d;
        const auto& names = r.rig->parameter_names();
        for (size_t i = 0; i < names.size(); ++i)
          d[py::str(names[i])] =
              py::make_tuple(r.rig->parameter_min()[i], r.rig->parameter_max()[i]);
        return d;
      },
      "{name: (min, max)} of every parameter.");
  cls.def_property_readonly("shape_names", [](const PyRig& r) {
    std::vector<std::string> names;
    for (const auto& s : r.rig->shapes) names.push_back(s.name);
    return names;
  });
  cls.def_property_readonly(
      "controls",
      [](const PyRig& r) {
        py::list list;
        for (const auto& c : r.rig->controls) {
          std::vector<std::string> shapes;
          for (const auto& d : c.drives) shapes.push_back(d.shape);
          py::dict d;
          d["name"] = c.name, d["group"] = c.group, d["min"] = c.min, d["max"] = c.max;
          d["default"] = c.default_value, d["drives"] = shapes;
          list.append(d);
        }
        return list;
      },
      "The controls as dicts: name, group, min, max, default, drives (shape names).");
  cls.def_property_readonly("joint_names", [](const PyRig& r) {
    std::vector<std::string> names;
    for (const auto& j : r.rig->joints) names.push_back(j.name);
    return names;
  });
  cls.def_property_readonly("num_vertices",
                            [](const PyRig& r) { return r.rig->neutral().trimesh.n_vertices(); });
  cls.def_property_readonly(
      "neutral", [](const PyRig& r) { return points(r.rig->neutral().trimesh, false); },
      "V x 3 float32 positions of the neutral mesh.");
  cls.def_property_readonly(
      "triangles", [](const PyRig& r) { return triangles(r.rig->neutral()); },
      "F x 3 int32 vertex indices.");
  cls.def_property_readonly("material_names", [](const PyRig& r) {
    std::vector<std::string> names;
    for (const auto& mat : r.rig->neutral().materials) names.push_back(mat.name);
    return names;
  });
  cls.def_property_readonly("face_materials", [](const PyRig& r) {
    const auto& f = r.rig->neutral().face_material;
    return py::array_t<uint16_t>(static_cast<py::ssize_t>(f.size()), f.data());
  });
  cls.def(
      "evaluate",
      [](PyRig& r, const py::object& params) {
        const rig::Mesh& mesh = r.evaluate_with().evaluate(parameter_argument(*r.rig, params));
        return py::make_tuple(points(mesh.trimesh, false), points(mesh.trimesh, true));
      },
      py::arg("params") = py::none(),
      R"((vertices, normals), each V x 3 float32 (new arrays): the rig posed by params, a
sequence of #P numbers in parameter_names order, a dict {name: value} over the defaults, or None
(the defaults). Values are clamped to the ranges, as `rigmap pose` does.)");
  cls.def(
      "write_obj",
      [](PyRig& r, const Path& path, const py::object& params) {
        const rig::Mesh& mesh = r.evaluate_with().evaluate(parameter_argument(*r.rig, params));
        rig::write_obj(mesh, path);
      },
      py::arg("path"), py::arg("params") = py::none(),
      "Writes the posed mesh as `rigmap pose -o` does (OBJ with normals, one usemtl per "
      "material).");
  cls.def(
      "bind",
      [](const PyRig& r, const py::object& track_arg) {
        const auto track = sequence_argument(track_arg);
        return rig::bind_track(track->sequence, *r.rig, track->name).parameters;
      },
      py::arg("track"),
      R"(frames x #P: the track's channels bound to the parameters by canonical channel name
(rig::bind_track, as every command does); parameters no channel drives keep their defaults.
rigmap.InputError when no channel names a parameter.)");
  cls.def(
      "parameters_at",
      [](const PyRig& r, const py::object& track_arg, int64_t frame) {
        const auto track = sequence_argument(track_arg);
        const int row = track->sequence.row_of_frame(frame);
        if (row < 0) {
          throw rig::InputError(track->name, "frame " + std::to_string(frame),
                                "not a frame of the track");
        }
        return Eigen::VectorXd(
            rig::bind_track(track->sequence, *r.rig, track->name).parameters.row(row).transpose());
      },
      py::arg("track"), py::arg("frame"),
      "The #P parameters of one frame of a track (`rigmap pose --params TRACK --frame N`).");
  bind_rig_solve(cls);
  cls.def("__repr__", [](const PyRig& r) {
    return "<rigmap.Rig " + r.rig->name + ": " + std::to_string(r.rig->parameter_names().size()) +
           " parameters, " + std::to_string(r.rig->neutral().trimesh.n_vertices()) + " vertices>";
  });

  m.def(
      "load_rig",
      [](const Path& spec, const Path& data_root, const Path& cache_dir) {
        auto r = std::make_shared<PyRig>();
        const rig::LoadOptions options = load_options(data_root, cache_dir);
        py::gil_scoped_release release;
        r->rig = std::make_shared<const rig::Rig>(rig::load_rig(spec, options));
        return r;
      },
      py::arg("spec"), py::arg("data_root") = "", py::arg("cache_dir") = "",
      R"(Loads a rig: "builtin:ict-character" (the default character), "builtin:ict-actor",
"builtin:actor", "builtin:character", a *.rig.json, a folder of OBJs (the ICT-FaceKit layout) or a
.glb / .gltf. data_root resolves a rig description's "data:" paths (default: $RIGMAP_DATA_ROOT,
else ../shared/data, as the command line); cache_dir keeps OBJ folders' imports (default:
$RIGMAP_CACHE_DIR). Releases the GIL.)");
  m.def(
      "read_mesh",
      [](const Path& path) {
        rig::Mesh mesh;
        {
          py::gil_scoped_release release;
          mesh = rig::read_mesh(path);
        }
        return py::make_tuple(points(mesh.trimesh, false), triangles(mesh));
      },
      py::arg("path"),
      "(vertices V x 3 float32, triangles F x 3 int32) of an OBJ, PLY or OFF file.");
}

}  // namespace rigmap_python
