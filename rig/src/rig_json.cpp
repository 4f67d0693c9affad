// The rig description file (*.rig.json) and the OBJ-folder importer.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <thread>

#include "base/atomic_file.h"
#include "obj_subset.h"
#include "rig/builtin.h"
#include "rig/error.h"
#include "rig/mesh_io.h"
#include "rig/rig_io.h"
#include "rig_cache.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace rig {

namespace {

// The vertices that move more than `tolerance` (in any coordinate) from `neutral` to `target`,
// with their deltas, computed in float as OpenMesh's point difference.
Blendshape blendshape_from_points(const std::string& name, const OpenMesh::Vec3f* neutral,
                                  const OpenMesh::Vec3f* target, size_t n, double tolerance) {
  Blendshape s;
  s.name = name;
  for (size_t v = 0; v < n; ++v) {
    const OpenMesh::Vec3f d = target[v] - neutral[v];
    const double m = std::max({std::abs(d[0]), std::abs(d[1]), std::abs(d[2])});
    if (m > tolerance) {
      s.vertices.push_back(static_cast<uint32_t>(v));
      s.deltas.emplace_back(d[0], d[1], d[2]);
    }
  }
  return s;
}

}  // namespace

Blendshape blendshape_from_meshes(const std::string& name, const Mesh& neutral, const Mesh& target,
                                  const std::string& target_file, double tolerance) {
  const TriMesh& a = neutral.trimesh;
  const TriMesh& b = target.trimesh;
  if (a.n_vertices() != b.n_vertices())
    throw InputError(target_file, "",
                     "has " + std::to_string(b.n_vertices()) + " vertices, the neutral has " +
                         std::to_string(a.n_vertices()));
  if (a.n_faces() != b.n_faces())
    throw InputError(target_file, "",
                     "has " + std::to_string(b.n_faces()) + " triangles, the neutral has " +
                         std::to_string(a.n_faces()));
  for (size_t f = 0; f < a.n_faces(); ++f) {
    const OpenMesh::FaceHandle fh(static_cast<int>(f));
    auto ia = a.cfv_iter(fh);
    auto ib = b.cfv_iter(fh);
    for (int k = 0; k < 3; ++k, ++ia, ++ib)
      if (ia->idx() != ib->idx())
        throw InputError(target_file, "triangle " + std::to_string(f),
                         "uses vertex " + std::to_string(ib->idx() + 1) +
                             " where the neutral uses vertex " + std::to_string(ia->idx() + 1) +
                             " (the face lists differ)");
  }
  return blendshape_from_points(name, a.points(), b.points(), a.n_vertices(), tolerance);
}

namespace {

class Reader {
 public:
  Reader(std::string file, LoadOptions opt) : file_(std::move(file)), opt_(std::move(opt)) {
    dir_ = fs::path(file_).parent_path();
  }

  [[noreturn]] void fail(const std::string& key, const std::string& msg) const {
    throw InputError(file_, key, msg);
  }

  void allow_keys(const json& j, const std::string& key, std::initializer_list<const char*> keys) {
    if (!j.is_object()) fail(key, "expected an object, found " + std::string(j.type_name()));
    for (auto it = j.begin(); it != j.end(); ++it) {
      bool ok = false;
      for (const char* k : keys) ok = ok || it.key() == k;
      if (!ok) {
        std::string list;
        for (const char* k : keys) list += std::string(list.empty() ? "" : ", ") + k;
        fail(key.empty() ? it.key() : key + "." + it.key(),
             "unknown key (expected one of " + list + ")");
      }
    }
  }

  double number(const json& j, const std::string& key) {
    if (!j.is_number()) fail(key, "expected a number, found " + std::string(j.type_name()));
    const double v = j.get<double>();
    if (!std::isfinite(v)) fail(key, "expected a finite number");
    return v;
  }
  double number_or(const json& parent, const char* name, const std::string& key, double dflt) {
    auto it = parent.find(name);
    return it == parent.end() ? dflt : number(*it, key + "." + name);
  }
  std::string string(const json& j, const std::string& key) {
    if (!j.is_string()) fail(key, "expected a string, found " + std::string(j.type_name()));
    return j.get<std::string>();
  }
  std::string string_or(const json& parent, const char* name, const std::string& key,
                        const std::string& dflt) {
    auto it = parent.find(name);
    return it == parent.end() ? dflt : string(*it, key + "." + name);
  }
  const json& required(const json& parent, const char* name, const std::string& key) {
    auto it = parent.find(name);
    if (it == parent.end()) fail(key.empty() ? name : key + "." + name, "missing");
    return *it;
  }
  Eigen::Vector3d vec3(const json& j, const std::string& key) {
    if (!j.is_array() || j.size() != 3) fail(key, "expected [x, y, z]");
    return Eigen::Vector3d(number(j[0], key + "[0]"), number(j[1], key + "[1]"),
                           number(j[2], key + "[2]"));
  }
  Curve curve(const json& j, const std::string& key) {
    if (!j.is_array() || j.empty()) fail(key, "expected a list of [input, output] keys");
    Curve c;
    for (size_t i = 0; i < j.size(); ++i) {
      const std::string k = key + "[" + std::to_string(i) + "]";
      if (!j[i].is_array() || j[i].size() != 2) fail(k, "expected [input, output]");
      c.x.push_back(number(j[i][0], k + "[0]"));
      c.y.push_back(number(j[i][1], k + "[1]"));
      if (i > 0 && !(c.x[i] > c.x[i - 1])) fail(k, "key inputs must increase strictly");
    }
    return c;
  }

  std::string resolve(const std::string& p, const std::string& key) {
    if (p.rfind("data:", 0) == 0) {
      if (opt_.data_root.empty())
        fail(key, "'" + p + "' needs a data root (LoadOptions::data_root / --data-root)");
      return (fs::path(opt_.data_root) / p.substr(5)).string();
    }
    fs::path q(p);
    if (q.is_relative()) q = dir_ / q;
    return q.string();
  }

  Mesh mesh_at(const json& j, const std::string& key, std::string* resolved) {
    const std::string p = resolve(string(j, key), key);
    if (!fs::is_regular_file(p)) fail(key, "no such mesh file '" + p + "'");
    *resolved = p;
    return read_mesh(p, opt_.check_read);
  }

  json parse() {
    std::ifstream in(file_);
    if (!in) throw InputError(file_, "", "cannot open the rig description");
    json root;
    try {
      root = json::parse(in);
    } catch (const json::parse_error& e) {
      throw InputError(file_, "byte " + std::to_string(e.byte),
                       std::string("not JSON: ") + e.what());
    } catch (const json::exception& e) {  // e.g. out_of_range.406: a number too large for a double
      throw InputError(file_, "", std::string("not JSON: ") + e.what());
    }
    return root;
  }

  // The meshes the description names, resolved, without reading them.
  std::vector<std::pair<std::string, std::string>> mesh_paths() {
    const json root = parse();
    std::vector<std::pair<std::string, std::string>> out;
    auto add = [&](const json& parent, const char* name, const std::string& key) {
      if (!parent.is_object() || !parent.contains(name) || !parent[name].is_string()) return;
      const std::string p = parent[name].get<std::string>();
      if (p.rfind("builtin:", 0) != 0) out.emplace_back(key, resolve(p, key));
    };
    add(root, "neutral", "neutral");
    for (const char* list : {"identity", "shapes"}) {
      if (!root.is_object() || !root.contains(list) || !root[list].is_array()) continue;
      for (size_t i = 0; i < root[list].size(); ++i)
        add(root[list][i], "mesh", std::string(list) + "[" + std::to_string(i) + "].mesh");
    }
    return out;
  }

  Rig read() {
    const json root = parse();
    allow_keys(root, "",
               {"format", "version", "name", "neutral", "identity", "delta_tolerance", "shapes",
                "controls", "joints", "materials", "description"});
    if (root.contains("format") && string(root["format"], "format") != "rigmap-rig")
      fail("format", "expected \"rigmap-rig\"");
    if (root.contains("version") && number(root["version"], "version") != 1.0)
      fail("version", "only version 1 is known");
    Rig rig;
    rig.source = file_;
    rig.name = string_or(root, "name", "", fs::path(file_).stem().stem().string());
    const double tol = number_or(root, "delta_tolerance", "", opt_.delta_tolerance);
    const std::string neutral_spec = string(required(root, "neutral", ""), "neutral");
    Rig base;  // a built-in face to start from
    bool from_builtin = false;
    if (neutral_spec.rfind("builtin:", 0) == 0) {
      try {
        base = builtin_rig(neutral_spec.substr(8));
      } catch (const InputError& e) {
        fail("neutral", e.what());
      }
      rig.neutral_mesh = base.neutral_mesh;
      from_builtin = true;
    } else {
      std::string p;
      rig.neutral_mesh = mesh_at(root["neutral"], "neutral", &p);
    }
    const Mesh original_neutral = rig.neutral_mesh;
    // Identity components: neutral += w * (component - neutral).
    if (root.contains("identity")) {
      const json& ids = root["identity"];
      if (!ids.is_array()) fail("identity", "expected a list of {mesh, weight}");
      std::vector<Eigen::Vector3f> offset(rig.neutral_mesh.trimesh.n_vertices(),
                                          Eigen::Vector3f::Zero());
      for (size_t i = 0; i < ids.size(); ++i) {
        const std::string key = "identity[" + std::to_string(i) + "]";
        allow_keys(ids[i], key, {"mesh", "weight"});
        std::string p;
        const Mesh m = mesh_at(required(ids[i], "mesh", key), key + ".mesh", &p);
        const double w = number(required(ids[i], "weight", key), key + ".weight");
        const Blendshape d = blendshape_from_meshes("identity", original_neutral, m, p, 0.0);
        for (size_t k = 0; k < d.vertices.size(); ++k)
          offset[d.vertices[k]] += static_cast<float>(w) * d.deltas[k];
      }
      TriMesh& tm = rig.neutral_mesh.trimesh;
      for (auto v : tm.vertices()) {
        const Eigen::Vector3f& o = offset[static_cast<size_t>(v.idx())];
        tm.point(v) += TriMesh::Point(o.x(), o.y(), o.z());
      }
      compute_normals(tm);
    }
    if (root.contains("materials")) {
      const json& mats = root["materials"];
      if (!mats.is_object()) fail("materials", "expected an object {name: {color, ...}}");
      for (auto it = mats.begin(); it != mats.end(); ++it) {
        const std::string key = "materials." + it.key();
        allow_keys(it.value(), key, {"color", "specular", "shininess", "opacity", "visible"});
        Material* m = nullptr;
        for (Material& x : rig.neutral_mesh.materials)
          if (x.name == it.key()) m = &x;
        if (!m) fail(key, "the neutral has no material '" + it.key() + "'");
        if (it.value().contains("color")) {
          const Eigen::Vector3d c = vec3(it.value()["color"], key + ".color");
          for (int k = 0; k < 3; ++k) {
            if (c[k] < 0.0 || c[k] > 1.0) fail(key + ".color", "components must be in [0, 1]");
            m->color[static_cast<size_t>(k)] = static_cast<float>(c[k]);
          }
        }
        m->specular = static_cast<float>(number_or(it.value(), "specular", key, m->specular));
        m->shininess = static_cast<float>(number_or(it.value(), "shininess", key, m->shininess));
        m->opacity = static_cast<float>(number_or(it.value(), "opacity", key, m->opacity));
        if (m->opacity < 0.0f || m->opacity > 1.0f) fail(key + ".opacity", "expected 0..1");
        if (it.value().contains("visible")) {
          if (!it.value()["visible"].is_boolean()) fail(key + ".visible", "expected true or false");
          m->visible = it.value()["visible"].get<bool>();
        }
      }
    }
    // Shapes.
    if (root.contains("shapes")) {
      const json& shapes = root["shapes"];
      if (!shapes.is_array()) fail("shapes", "expected a list");
      for (size_t i = 0; i < shapes.size(); ++i) {
        const std::string key = "shapes[" + std::to_string(i) + "]";
        const json& s = shapes[i];
        allow_keys(s, key,
                   {"name", "mesh", "builtin", "vertices", "deltas", "combination", "min", "max",
                    "default"});
        Blendshape b;
        const std::string name = string(required(s, "name", key), key + ".name");
        int sources =
            int(s.contains("mesh")) + int(s.contains("builtin")) + int(s.contains("deltas"));
        if (sources != 1 && !(sources == 0 && s.contains("combination")))
          fail(key, "give exactly one of mesh, builtin or vertices+deltas");
        if (s.contains("mesh")) {
          std::string p;
          const Mesh m = mesh_at(s["mesh"], key + ".mesh", &p);
          b = blendshape_from_meshes(name, original_neutral, m, p, tol);
        } else if (s.contains("builtin")) {
          if (!from_builtin) fail(key + ".builtin", "the neutral is not a built-in face");
          const std::string from = string(s["builtin"], key + ".builtin");
          const int k = base.shape_index(from);
          if (k < 0) fail(key + ".builtin", "unknown shape '" + from + "' in " + neutral_spec);
          b = base.shapes[static_cast<size_t>(k)];
          b.combination.clear();
        } else if (s.contains("deltas")) {
          const json& vs = required(s, "vertices", key);
          const json& ds = s["deltas"];
          if (!vs.is_array() || !ds.is_array() || vs.size() != ds.size())
            fail(key, "vertices and deltas must be lists of the same length");
          for (size_t k = 0; k < vs.size(); ++k) {
            const std::string vk = key + ".vertices[" + std::to_string(k) + "]";
            if (!vs[k].is_number_unsigned()) fail(vk, "expected a vertex index (0-based)");
            b.vertices.push_back(vs[k].get<uint32_t>());
            b.deltas.push_back(
                vec3(ds[k], key + ".deltas[" + std::to_string(k) + "]").cast<float>());
          }
        }
        b.name = name;
        if (s.contains("combination")) {
          const json& c = s["combination"];
          if (!c.is_array() || c.size() < 2)
            fail(key + ".combination", "expected a list of at least two shape names");
          for (size_t k = 0; k < c.size(); ++k)
            b.combination.push_back(string(c[k], key + ".combination[" + std::to_string(k) + "]"));
        }
        b.min = number_or(s, "min", key, 0.0);
        b.max = number_or(s, "max", key, 1.0);
        b.default_weight = number_or(s, "default", key, 0.0);
        rig.shapes.push_back(std::move(b));
      }
    } else if (from_builtin) {
      rig.shapes = base.shapes;
    }
    if (root.contains("controls")) {
      const json& cs = root["controls"];
      if (!cs.is_array()) fail("controls", "expected a list");
      for (size_t i = 0; i < cs.size(); ++i) {
        const std::string key = "controls[" + std::to_string(i) + "]";
        const json& c = cs[i];
        allow_keys(c, key, {"name", "group", "min", "max", "default", "drives"});
        Control ctl;
        ctl.name = string(required(c, "name", key), key + ".name");
        ctl.group = string_or(c, "group", key, "");
        ctl.min = number_or(c, "min", key, 0.0);
        ctl.max = number_or(c, "max", key, 1.0);
        ctl.default_value = number_or(c, "default", key, std::clamp(0.0, ctl.min, ctl.max));
        if (c.contains("drives")) {
          const json& ds = c["drives"];
          if (!ds.is_array()) fail(key + ".drives", "expected a list");
          for (size_t d = 0; d < ds.size(); ++d) {
            const std::string dk = key + ".drives[" + std::to_string(d) + "]";
            allow_keys(ds[d], dk, {"shape", "keys"});
            Drive dr;
            dr.shape = string(required(ds[d], "shape", dk), dk + ".shape");
            dr.curve = ds[d].contains("keys") ? curve(ds[d]["keys"], dk + ".keys")
                                              : Curve::linear(0.0, 0.0, 1.0, 1.0);
            ctl.drives.push_back(std::move(dr));
          }
        }
        rig.controls.push_back(std::move(ctl));
      }
    }
    if (root.contains("joints")) {
      const json& js = root["joints"];
      if (!js.is_array()) fail("joints", "expected a list");
      for (size_t i = 0; i < js.size(); ++i) {
        const std::string key = "joints[" + std::to_string(i) + "]";
        const json& j = js[i];
        allow_keys(j, key,
                   {"name", "pivot", "rotations", "vertices", "weights", "materials", "weight"});
        Joint jt;
        jt.name = string(required(j, "name", key), key + ".name");
        jt.pivot = vec3(required(j, "pivot", key), key + ".pivot");
        const json& rs = required(j, "rotations", key);
        if (!rs.is_array()) fail(key + ".rotations", "expected a list");
        for (size_t r = 0; r < rs.size(); ++r) {
          const std::string rk = key + ".rotations[" + std::to_string(r) + "]";
          allow_keys(rs[r], rk, {"axis", "driver", "keys"});
          JointRotation rot;
          rot.axis = vec3(required(rs[r], "axis", rk), rk + ".axis");
          if (!(rot.axis.norm() > 1e-12)) fail(rk + ".axis", "axis must be a non-zero vector");
          rot.axis.normalize();
          rot.driver = string(required(rs[r], "driver", rk), rk + ".driver");
          rot.degrees = curve(required(rs[r], "keys", rk), rk + ".keys");
          jt.rotations.push_back(std::move(rot));
        }
        const double w = number_or(j, "weight", key, 1.0);
        if (j.contains("vertices")) {
          const json& vs = j["vertices"];
          if (!vs.is_array()) fail(key + ".vertices", "expected a list of vertex indices");
          const json* ws = j.contains("weights") ? &j["weights"] : nullptr;
          if (ws && (!ws->is_array() || ws->size() != vs.size()))
            fail(key + ".weights", "expected one weight per vertex");
          for (size_t k = 0; k < vs.size(); ++k) {
            const std::string vk = key + ".vertices[" + std::to_string(k) + "]";
            if (!vs[k].is_number_unsigned()) fail(vk, "expected a vertex index (0-based)");
            jt.vertices.push_back(vs[k].get<uint32_t>());
            jt.weights.push_back(static_cast<float>(
                ws ? number((*ws)[k], key + ".weights[" + std::to_string(k) + "]") : w));
          }
        }
        if (j.contains("materials")) {
          const json& ms = j["materials"];
          if (!ms.is_array()) fail(key + ".materials", "expected a list of material names");
          const Mesh& nm = rig.neutral_mesh;
          std::vector<char> used(nm.trimesh.n_vertices(), 0);
          for (uint32_t v : jt.vertices) used[v] = 1;
          for (size_t k = 0; k < ms.size(); ++k) {
            const std::string mk = key + ".materials[" + std::to_string(k) + "]";
            const std::string mname = string(ms[k], mk);
            int mi = -1;
            for (size_t x = 0; x < nm.materials.size(); ++x)
              if (nm.materials[x].name == mname) mi = static_cast<int>(x);
            if (mi < 0) fail(mk, "the neutral has no material '" + mname + "'");
            for (auto f : nm.trimesh.faces())
              if (nm.face_material[static_cast<size_t>(f.idx())] == mi)
                for (auto v : nm.trimesh.fv_range(f))
                  if (!used[static_cast<size_t>(v.idx())]) {
                    used[static_cast<size_t>(v.idx())] = 1;
                    jt.vertices.push_back(static_cast<uint32_t>(v.idx()));
                    jt.weights.push_back(static_cast<float>(w));
                  }
          }
        }
        if (jt.vertices.empty()) fail(key, "a joint needs vertices or materials");
        rig.joints.push_back(std::move(jt));
      }
    }
    rig.index();
    return rig;
  }

 private:
  std::string file_;
  LoadOptions opt_;
  fs::path dir_;
};

struct FolderListing {
  std::string neutral;
  std::vector<std::string> shapes;  // sorted by file name
};

FolderListing list_obj_folder(const std::string& dir) {
  if (!fs::is_directory(dir)) throw InputError(dir, "", "not a folder");
  std::vector<fs::path> objs;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    std::string ext = e.path().extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (ext == ".obj") objs.push_back(e.path());
  }
  std::sort(objs.begin(), objs.end());
  FolderListing out;
  const std::regex identity("identity[0-9]+");
  for (const fs::path& p : objs) {
    const std::string stem = p.stem().string();
    if (stem.find("neutral") != std::string::npos) {
      if (!out.neutral.empty())
        throw InputError(dir, "",
                         "two neutral meshes: " + fs::path(out.neutral).filename().string() +
                             " and " + p.filename().string());
      out.neutral = p.string();
    } else if (!std::regex_match(stem, identity)) {
      out.shapes.push_back(p.string());
    }
  }
  if (out.neutral.empty())
    throw InputError(dir, "", "no neutral mesh (an OBJ whose name contains \"neutral\")");
  if (out.shapes.empty()) throw InputError(dir, "", "no blendshape OBJs beside the neutral");
  return out;
}

}  // namespace

Rig read_rig_json(const std::string& path, const LoadOptions& options) {
  if (options.check_read) options.check_read(path);
  Reader r(path, options);
  return r.read();
}

std::vector<std::pair<std::string, std::string>> rig_json_mesh_paths(const std::string& path,
                                                                     const LoadOptions& options) {
  Reader r(path, options);
  return r.mesh_paths();
}

Rig import_obj_folder(const std::string& dir, const LoadOptions& options) {
  const FolderListing l = list_obj_folder(dir);
  Rig rig;
  rig.source = dir;
  rig.name = fs::path(dir).filename().string();
  if (rig.name.empty()) rig.name = fs::path(dir).parent_path().filename().string();
  // Every file the import opens is checked first (rigmap run --inputs-under), before any is read.
  if (options.check_read) {
    options.check_read(l.neutral);
    for (const std::string& p : l.shapes) options.check_read(p);
  }
  // With a cache folder, a cached import of exactly these file contents is taken as it is.
  const std::string cache_dir = detail::rig_cache_dir(options.cache_dir);
  const std::string cache_file =
      cache_dir.empty() ? std::string()
                        : detail::rig_cache_file(cache_dir, dir, options.delta_tolerance);
  if (!cache_file.empty() && detail::read_rig_cache(cache_file, rig)) {
    rig.index();
    return rig;
  }
  // rigmap's own OBJ parser when the neutral is in its subset: a shape whose polygons are the
  // neutral's (so OpenMesh would build the same triangles) needs no mesh of its own, only its
  // positions; any other file goes through read_mesh and blendshape_from_meshes, whose checks
  // and messages stay. The files are parsed on a few threads, each into its own slot.
  detail::ObjText neutral_text;
  bool fast = detail::parse_obj_subset(l.neutral, neutral_text);
  if (fast && options.check_read && !neutral_text.mtllib.empty())
    options.check_read((fs::path(l.neutral).parent_path() / neutral_text.mtllib).string());
  fast = fast && detail::mesh_from_obj(neutral_text, l.neutral, rig.neutral_mesh);
  if (!fast) rig.neutral_mesh = read_mesh(l.neutral, options.check_read);
  rig.shapes.resize(l.shapes.size());
  std::vector<std::exception_ptr> errors(l.shapes.size());
  auto load_shape = [&](size_t i) {
    const std::string& p = l.shapes[i];
    const std::string name = fs::path(p).stem().string();
    try {
      detail::ObjText t;
      if (fast && detail::parse_obj_subset(p, t) &&
          t.positions.size() == neutral_text.positions.size() &&
          t.polygon_sizes == neutral_text.polygon_sizes && t.corners == neutral_text.corners) {
        rig.shapes[i] =
            blendshape_from_points(name, neutral_text.positions.data(), t.positions.data(),
                                   t.positions.size(), options.delta_tolerance);
      } else {
        const Mesh m = read_mesh(p, options.check_read);
        rig.shapes[i] =
            blendshape_from_meshes(name, rig.neutral_mesh, m, p, options.delta_tolerance);
      }
    } catch (...) {
      errors[i] = std::current_exception();
    }
  };
  const size_t threads = std::min<size_t>(
      l.shapes.size(), std::max(1u, std::min(8u, std::thread::hardware_concurrency())));
  std::atomic<size_t> next{0};
  std::vector<std::thread> pool;
  for (size_t t = 1; t < threads; ++t)
    pool.emplace_back([&] {
      for (size_t i; (i = next++) < l.shapes.size();) load_shape(i);
    });
  for (size_t i; (i = next++) < l.shapes.size();) load_shape(i);
  for (std::thread& t : pool) t.join();
  for (const std::exception_ptr& e : errors)  // the first failing file in name order
    if (e) std::rethrow_exception(e);
  // Cached only when every input is in the folder, which the cache key covers (a material
  // library elsewhere is not).
  const bool mtl_in_folder = neutral_text.mtllib.find_first_of("/\\") == std::string::npos;
  if (fast && mtl_in_folder && !cache_file.empty())
    detail::write_rig_cache(cache_file, neutral_text, rig);
  rig.index();
  return rig;
}

void write_obj_folder_rig_json(const std::string& dir, const std::string& out_path,
                               const LoadOptions& options) {
  const Rig rig = import_obj_folder(dir, options);  // validates every file first
  const FolderListing l = list_obj_folder(dir);
  fs::path out_dir = fs::path(out_path).parent_path();
  if (out_dir.empty()) out_dir = ".";
  auto rel = [&](const std::string& p) {
    std::error_code ec;
    const fs::path r = fs::relative(fs::absolute(p), fs::absolute(out_dir), ec);
    return ec || r.empty() ? fs::absolute(p).string() : r.generic_string();
  };
  json j;
  j["format"] = "rigmap-rig";
  j["version"] = 1;
  j["name"] = rig.name;
  j["neutral"] = rel(l.neutral);
  j["delta_tolerance"] = options.delta_tolerance;
  json shapes = json::array();
  for (const std::string& p : l.shapes)
    shapes.push_back({{"name", fs::path(p).stem().string()}, {"mesh", rel(p)}});
  j["shapes"] = shapes;
  rigmap::write_file_atomically(out_path, [&](std::ostream& out) { out << j.dump(2) << "\n"; });
}

}  // namespace rig
