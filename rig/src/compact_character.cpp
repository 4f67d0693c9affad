#include "rig/compact_character.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <utility>
#include <vector>

#include "base/atomic_file.h"
#include "compact_head.h"
#include "rig/error.h"
#include "rig/mesh_io.h"

namespace fs = std::filesystem;

namespace rig {

namespace {

using V3 = Eigen::Vector3d;
using Keys = std::vector<std::pair<double, double>>;

double smoothstep(double a, double b, double x) {
  const double t = std::clamp((x - a) / (b - a), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

// The stylisation of rig/compact_character.h, its landmarks found on the identity's neutral.
struct Stylisation {
  CompactCharacterOptions o;
  V3 eye[2];
  V3 nose;
  double eye_y = 0.0;

  V3 operator()(const V3& p_in) const {
    V3 p = p_in;
    V3 d = V3::Zero();
    for (const V3& c : eye) {
      const V3 r = p - c;
      d += o.eye_scale * std::exp(-r.squaredNorm() / (2.0 * o.eye_radius * o.eye_radius)) * r;
    }
    p += d;
    const V3 r = p - nose;
    p += o.nose_scale * std::exp(-r.squaredNorm() / (2.0 * o.nose_radius * o.nose_radius)) * r;
    const double y0 = eye_y + o.brow;
    const double y = p.y();
    p.y() = y + o.forehead * std::max(0.0, y - y0) * smoothstep(y0, y0 + 8.0, y);
    const double wider = 1.0 + o.cranium * smoothstep(y0, y0 + 10.0, y);
    const double narrower = 1.0 - o.jaw * smoothstep(eye_y - o.jaw_top, eye_y - o.jaw_bottom, y);
    p.x() *= wider * narrower;
    return p;
  }
};

std::vector<int> vertices_of(const Mesh& mesh, const std::string& material) {
  std::vector<int> out;
  for (const auto f : mesh.trimesh.faces()) {
    const Material& m = mesh.materials[mesh.face_material[static_cast<size_t>(f.idx())]];
    if (m.name == material)
      for (const auto v : mesh.trimesh.fv_range(f)) out.push_back(v.idx());
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

nlohmann::ordered_json keys_json(const Keys& keys) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const auto& [in, value] : keys) out.push_back({in, value});
  return out;
}

struct DriveSpec {
  std::string shape;
  Keys keys;
};

nlohmann::ordered_json control(const std::string& name, const std::string& group, double lo,
                               double hi, const std::vector<DriveSpec>& drives) {
  nlohmann::ordered_json c;
  c["name"] = name;
  c["group"] = group;
  c["min"] = lo;
  c["max"] = hi;
  c["default"] = 0;
  nlohmann::ordered_json d = nlohmann::ordered_json::array();
  for (const DriveSpec& s : drives) d.push_back({{"shape", s.shape}, {"keys", keys_json(s.keys)}});
  c["drives"] = d;
  return c;
}

// Both sides of a sided ICT shape with the same keys.
void sided(std::vector<DriveSpec>& drives, const std::string& shape, const Keys& keys) {
  drives.push_back({shape + "_L", keys});
  drives.push_back({shape + "_R", keys});
}

nlohmann::ordered_json material(double r, double g, double b, double specular, double shininess) {
  return {{"color", {r, g, b}}, {"specular", specular}, {"shininess", shininess}};
}

}  // namespace

void make_compact_character(const std::string& ict_dir, const std::string& out_dir,
                            const CompactCharacterOptions& options) {
  using namespace compact_detail;
  const std::string neutral_path = (fs::path(ict_dir) / "generic_neutral_mesh.obj").string();
  const Mesh ict = read_mesh(neutral_path);
  const size_t n = ict.trimesh.n_vertices();

  // 1. The identity: ICT's neutral plus the weighted identity components, in double.
  std::vector<int> all(n);
  for (size_t v = 0; v < n; ++v) all[v] = static_cast<int>(v);
  std::vector<std::string> identity_files;
  for (size_t i = 0; i < options.identity.size(); ++i) {
    char name[16];
    std::snprintf(name, sizeof name, "identity%03zu", i);
    identity_files.push_back(name);
  }
  const auto identity = read_ict_offsets(ict_dir, identity_files, ict.trimesh, all);
  std::vector<V3> base(n);
  for (size_t v = 0; v < n; ++v) {
    const auto& p = ict.trimesh.point(OpenMesh::VertexHandle(static_cast<int>(v)));
    base[v] = V3(p[0], p[1], p[2]);
    for (size_t i = 0; i < identity.size(); ++i) base[v] += options.identity[i] * identity[i][v];
  }

  // 2. The stylisation's landmarks on the identity: the eyeballs' centres, the nose tip.
  Stylisation style;
  style.o = options;
  const char* const sclera[2] = {"M_ScleraLeft", "M_ScleraRight"};
  for (int e = 0; e < 2; ++e) {
    const std::vector<int> vs = vertices_of(ict, sclera[e]);
    if (vs.empty()) throw InputError(neutral_path, "", std::string("no ") + sclera[e] + " faces");
    V3 lo = V3::Constant(1e30), hi = -lo;
    for (const int v : vs) {
      lo = lo.cwiseMin(base[static_cast<size_t>(v)]);
      hi = hi.cwiseMax(base[static_cast<size_t>(v)]);
    }
    style.eye[e] = (lo + hi) / 2.0;
  }
  style.eye_y = (style.eye[0].y() + style.eye[1].y()) / 2.0;
  const std::vector<int> skin = vertices_of(ict, "M_Face");
  if (skin.empty()) throw InputError(neutral_path, "", "no M_Face faces");
  style.nose = base[static_cast<size_t>(skin.front())];
  for (const int v : skin)
    if (base[static_cast<size_t>(v)].z() > style.nose.z())
      style.nose = base[static_cast<size_t>(v)];

  Mesh styled = ict;
  for (size_t v = 0; v < n; ++v) {
    const V3 q = style(base[v]);
    styled.trimesh.point(OpenMesh::VertexHandle(static_cast<int>(v))) = TriMesh::Point(
        static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z()));
  }
  compute_normals(styled.trimesh);

  // 3. Decimated as the actor is.
  const CompactHead head = decimate_ict_head(styled, neutral_path, options.target_vertices);
  fs::create_directories(out_dir);
  write_obj(head.mesh, (fs::path(out_dir) / "ict-character.obj").string());

  // The controls (they name the ICT shapes the character needs; step 5 of the header).
  std::vector<nlohmann::ordered_json> controls;
  {
    std::vector<DriveSpec> d;
    d.push_back({"jawOpen", {{0, 0}, {0.3, 0.2}, {1, 1}}});
    sided(d, "mouthLowerDown", {{0, 0}, {0.5, 0}, {1, 0.35}});
    controls.push_back(control("mouth_open", "mouth", 0, 1, d));
  }
  {
    std::vector<DriveSpec> d;
    sided(d, "mouthSmile", {{0, 0}, {1, 1}});
    sided(d, "cheekSquint", {{0, 0}, {0.4, 0}, {1, 0.5}});
    sided(d, "eyeSquint", {{0, 0}, {0.6, 0}, {1, 0.3}});
    sided(d, "mouthFrown", {{-1, 1}, {0, 0}});
    d.push_back({"mouthShrugLower", {{-1, 0.4}, {-0.3, 0}, {0, 0}}});
    controls.push_back(control("smile", "mouth", -1, 1, d));
  }
  controls.push_back(control(
      "pucker", "mouth", 0, 1,
      {{"mouthPucker", {{0, 0}, {1, 1}}}, {"mouthFunnel", {{0, 0}, {0.5, 0.25}, {1, 0.1}}}}));
  {
    std::vector<DriveSpec> d;
    sided(d, "browInnerUp", {{0, 0}, {1, 1}});
    sided(d, "browOuterUp", {{0, 0}, {0.3, 0}, {1, 0.8}});
    sided(d, "eyeWide", {{0, 0}, {0.5, 0}, {1, 0.4}});
    sided(d, "browDown", {{-1, 1}, {0, 0}});
    sided(d, "noseSneer", {{-1, 0.25}, {-0.5, 0}, {0, 0}});
    controls.push_back(control("brows", "brows", -1, 1, d));
  }
  controls.push_back(control("blink_L", "eyes", 0, 1, {{"eyeBlink_L", {{0, 0}, {1, 1}}}}));
  controls.push_back(control("blink_R", "eyes", 0, 1, {{"eyeBlink_R", {{0, 0}, {1, 1}}}}));
  // +eyes_x looks towards the character's left (+x), +eyes_y up, as builtin:character's.
  controls.push_back(control("eyes_x", "eyes", -1, 1,
                             {{"eyeLookOut_L", {{0, 0}, {1, 1}}},
                              {"eyeLookIn_R", {{0, 0}, {1, 1}}},
                              {"eyeLookIn_L", {{-1, 1}, {0, 0}}},
                              {"eyeLookOut_R", {{-1, 1}, {0, 0}}}}));
  controls.push_back(control("eyes_y", "eyes", -1, 1,
                             {{"eyeLookUp_L", {{0, 0}, {1, 1}}},
                              {"eyeLookUp_R", {{0, 0}, {1, 1}}},
                              {"eyeLookDown_L", {{-1, 1}, {0, 0}}},
                              {"eyeLookDown_R", {{-1, 1}, {0, 0}}}}));
  controls.push_back(control("mouth_side", "mouth", -1, 1,
                             {{"mouthLeft", {{0, 0}, {1, 1}}},
                              {"jawLeft", {{0, 0}, {1, 0.3}}},
                              {"mouthRight", {{-1, 1}, {0, 0}}},
                              {"jawRight", {{-1, 0.3}, {0, 0}}}}));
  {
    std::vector<DriveSpec> d;
    sided(d, "noseSneer", {{0, 0}, {1, 1}});
    sided(d, "mouthUpperUp", {{0, 0}, {0.5, 0}, {1, 0.4}});
    controls.push_back(control("sneer", "mouth", 0, 1, d));
  }
  {
    std::vector<DriveSpec> d;
    sided(d, "cheekPuff", {{0, 0}, {1, 1}});
    controls.push_back(control("cheek_puff", "mouth", 0, 1, d));
  }

  // The ICT shapes the controls drive, in name order, and those the correctives are made of.
  std::vector<std::string> files;
  for (const auto& c : controls)
    for (const auto& d : c["drives"]) files.push_back(d["shape"].get<std::string>());
  std::sort(files.begin(), files.end());
  files.erase(std::unique(files.begin(), files.end()), files.end());
  struct Corrective {
    std::string name;
    std::vector<std::string> inputs;
    std::string from;  // the ICT shape whose stylised delta, times `weight`, it adds
    double weight;
  };
  const std::vector<Corrective> correctives = {
      {"smile_open_L", {"mouthSmile_L", "jawOpen"}, "mouthUpperUp_L", 0.4},
      {"smile_open_R", {"mouthSmile_R", "jawOpen"}, "mouthUpperUp_R", 0.4},
      {"pucker_open", {"mouthPucker", "jawOpen"}, "mouthFunnel", 0.5},
  };
  for (const Corrective& c : correctives)
    if (std::find(files.begin(), files.end(), c.from) == files.end()) files.push_back(c.from);
  const auto offsets = read_ict_offsets(ict_dir, files, ict.trimesh, head.original);

  // Each shape through the stylisation, at the kept vertices (step 4 of the header).
  const auto styled_delta = [&](size_t file, double weight) {
    std::vector<V3> delta(head.original.size());
    for (size_t k = 0; k < delta.size(); ++k) {
      const V3& p = base[static_cast<size_t>(head.original[k])];
      delta[k] = style(p + weight * offsets[file][k]) - style(p);
    }
    return delta;
  };
  nlohmann::ordered_json shapes = nlohmann::ordered_json::array();
  size_t driven = 0;
  for (size_t f = 0; f < files.size(); ++f) {
    const bool used = std::any_of(controls.begin(), controls.end(), [&](const auto& c) {
      for (const auto& d : c["drives"])
        if (d["shape"] == files[f]) return true;
      return false;
    });
    if (!used) continue;
    shapes.push_back(sparse_shape_json(files[f], styled_delta(f, 1.0)));
    ++driven;
  }
  for (const Corrective& c : correctives) {
    const size_t f =
        static_cast<size_t>(std::find(files.begin(), files.end(), c.from) - files.begin());
    nlohmann::ordered_json s = sparse_shape_json(c.name, styled_delta(f, c.weight));
    nlohmann::ordered_json shape;
    shape["name"] = c.name;
    shape["combination"] = c.inputs;
    shape["vertices"] = s["vertices"];
    shape["deltas"] = s["deltas"];
    shapes.push_back(shape);
  }

  nlohmann::ordered_json rig;
  rig["format"] = "rigmap-rig";
  rig["version"] = 1;
  rig["name"] = "ict-character";
  rig["description"] =
      "builtin:ict-character, a stylised character: ICT-FaceKit (MIT, LICENSE beside this file) "
      "moved along its identity components, stylised (larger eyes, smaller nose, taller "
      "forehead, narrower jaw) and decimated to " +
      std::to_string(head.mesh.trimesh.n_vertices()) + " vertices, " + std::to_string(driven) +
      " ICT expression shapes and " + std::to_string(correctives.size()) +
      " correctives driven by slider controls named like builtin:character's "
      "(rig/compact_character.h; made by `make character`).";
  rig["neutral"] = "ict-character.obj";
  rig["shapes"] = shapes;
  rig["controls"] = controls;
  nlohmann::ordered_json materials;
  materials["M_Face"] = material(0.86, 0.60, 0.47, 0.12, 20);
  materials["M_BackHead"] = material(0.86, 0.60, 0.47, 0.12, 20);
  materials["M_Lips"] = material(0.74, 0.28, 0.34, 0.20, 28);
  materials["M_GumsTongue"] = material(0.62, 0.20, 0.24, 0.30, 40);
  materials["M_Teeth"] = material(0.93, 0.92, 0.88, 0.45, 56);
  materials["M_ScleraLeft"] = material(0.92, 0.92, 0.94, 0.60, 64);
  materials["M_ScleraRight"] = material(0.92, 0.92, 0.94, 0.60, 64);
  materials["M_IrisLeft"] = material(0.10, 0.36, 0.52, 0.05, 32);
  materials["M_IrisRight"] = material(0.10, 0.36, 0.52, 0.05, 32);
  materials["M_EyeLashes"] = material(0.03, 0.02, 0.03, 0.0, 8);
  rig["materials"] = materials;
  rigmap::write_file_atomically((fs::path(out_dir) / "ict-character.rig.json").string(),
                                [&](std::ostream& os) { os << rig.dump() << "\n"; });
}

}  // namespace rig
