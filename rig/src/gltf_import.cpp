// glTF 2.0 / GLB morph targets in (import_gltf, rig/rig_io.h), through gltf_reader.h.
#include <Eigen/Geometry>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>

#include "gltf_reader.h"
#include "rig/error.h"
#include "rig/mesh_io.h"
#include "rig/rig_io.h"

namespace fs = std::filesystem;

namespace rig {

using gltf::GltfReader;
using gltf::kMaxVertices;
using gltf::kUndecodable;
using gltf::load_model;
using gltf::node_matrix;

Rig import_gltf(const std::string& path, const LoadOptions& options) {
  tinygltf::Model model;
  load_model(path, options, model);
  GltfReader rd(path, model);

  // Which meshes: those with morph targets, else all.
  std::vector<char> has_targets(model.meshes.size(), 0);
  bool any = false;
  for (size_t i = 0; i < model.meshes.size(); ++i)
    for (const auto& prim : model.meshes[i].primitives)
      if (!prim.targets.empty()) has_targets[i] = 1, any = true;
  // Instances: nodes reaching a mesh, with world transforms (identity for skinned meshes).
  struct Instance {
    int mesh;
    Eigen::Matrix4d world;
  };
  std::vector<Instance> instances;
  std::vector<int> roots;
  if (!model.scenes.empty()) {
    const int s =
        model.defaultScene >= 0 && static_cast<size_t>(model.defaultScene) < model.scenes.size()
            ? model.defaultScene
            : 0;
    roots = model.scenes[static_cast<size_t>(s)].nodes;
  } else {
    std::vector<char> child(model.nodes.size(), 0);
    for (const auto& n : model.nodes)
      for (int c : n.children)
        if (c >= 0 && static_cast<size_t>(c) < child.size()) child[static_cast<size_t>(c)] = 1;
    for (size_t i = 0; i < model.nodes.size(); ++i)
      if (!child[i]) roots.push_back(static_cast<int>(i));
  }
  std::vector<std::pair<int, Eigen::Matrix4d>> stack;
  for (int r : roots) stack.emplace_back(r, Eigen::Matrix4d::Identity());
  size_t guard = 0;
  while (!stack.empty()) {
    auto [ni, parent] = stack.back();
    stack.pop_back();
    if (ni < 0 || static_cast<size_t>(ni) >= model.nodes.size())
      throw InputError(path, "nodes", "node " + std::to_string(ni) + " does not exist");
    if (++guard > 100000) throw InputError(path, "nodes", "the node hierarchy has a cycle");
    const tinygltf::Node& n = model.nodes[static_cast<size_t>(ni)];
    const Eigen::Matrix4d world = parent * node_matrix(n);
    if (n.mesh >= 0) {
      if (static_cast<size_t>(n.mesh) >= model.meshes.size())
        throw InputError(path, "nodes[" + std::to_string(ni) + "].mesh", "mesh does not exist");
      if (!any || has_targets[static_cast<size_t>(n.mesh)])
        instances.push_back({n.mesh, n.skin >= 0 ? Eigen::Matrix4d::Identity() : world});
    }
    for (int c : n.children) stack.emplace_back(c, world);
  }
  if (instances.empty()) throw InputError(path, "", "no mesh in the scene");

  std::vector<Eigen::Vector3f> positions;
  std::vector<std::array<uint32_t, 3>> tris;
  std::vector<uint16_t> tri_mat;
  std::vector<Material> materials;
  std::map<int, uint16_t> material_of;
  std::map<std::string, size_t> shape_of;
  std::vector<std::string> shape_names;
  std::vector<double> shape_default;
  std::vector<std::vector<std::pair<uint32_t, Eigen::Vector3f>>> shape_deltas;
  auto material_index = [&](int material) -> uint16_t {
    auto mit = material_of.find(material);
    if (mit != material_of.end()) return mit->second;
    Material m;
    if (material >= 0 && static_cast<size_t>(material) < model.materials.size()) {
      const tinygltf::Material& gm = model.materials[static_cast<size_t>(material)];
      m.name = gm.name.empty() ? "material" + std::to_string(material) : gm.name;
      const auto& bc = gm.pbrMetallicRoughness.baseColorFactor;
      if (bc.size() >= 3) m.color = {float(bc[0]), float(bc[1]), float(bc[2])};
      if (gm.alphaMode == "BLEND" && bc.size() >= 4) m.opacity = float(bc[3]);
      m.specular = float(0.5 * (1.0 - gm.pbrMetallicRoughness.roughnessFactor) + 0.05);
    } else {
      m.name = "default";
    }
    const uint16_t index = static_cast<uint16_t>(materials.size());
    materials.push_back(m);
    material_of[material] = index;
    return index;
  };
  for (const Instance& inst : instances) {
    // (POSITION, target POSITIONs) -> (first vertex, count) among this instance's primitives.
    std::map<std::vector<int>, std::pair<uint32_t, size_t>> shared_vertices;
    const tinygltf::Mesh& mesh = model.meshes[static_cast<size_t>(inst.mesh)];
    const std::string mkey = "meshes[" + std::to_string(inst.mesh) + "]";
    std::vector<std::string> names;
    if (mesh.extras.Has("targetNames")) {
      const tinygltf::Value& tn = mesh.extras.Get("targetNames");
      for (size_t k = 0; tn.IsArray() && k < tn.ArrayLen(); ++k)
        names.push_back(tn.Get(static_cast<int>(k)).IsString()
                            ? tn.Get(static_cast<int>(k)).Get<std::string>()
                            : "");
    }
    const Eigen::Matrix3d lin = inst.world.topLeftCorner<3, 3>();
    const Eigen::Vector3d off = inst.world.topRightCorner<3, 1>();
    for (size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
      const tinygltf::Primitive& prim = mesh.primitives[pi];
      const std::string pkey = mkey + ".primitives[" + std::to_string(pi) + "]";
      for (const char* u : kUndecodable)
        if (prim.extensions.count(u))
          throw InputError(path, pkey + ".extensions",
                           std::string("uses ") + u + ", which rigmap cannot decode");
      if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != -1)
        throw InputError(path, pkey + ".mode",
                         "only TRIANGLES (4) are read, found " + std::to_string(prim.mode));
      auto pos_it = prim.attributes.find("POSITION");
      if (pos_it == prim.attributes.end())
        throw InputError(path, pkey + ".attributes", "no POSITION");
      // A primitive with the POSITION and targets of an earlier one of this instance shares its
      // vertices (one vertex set, a primitive per material, as rigmap export writes).
      std::vector<int> key{pos_it->second};
      for (const auto& target : prim.targets) {
        auto it = target.find("POSITION");
        key.push_back(it == target.end() ? -1 : it->second);
      }
      auto shared = shared_vertices.find(key);
      if (shared != shared_vertices.end()) {
        const size_t count = shared->second.second;
        std::vector<uint32_t> idx;
        if (prim.indices >= 0) {
          idx = rd.indices(prim.indices, count, pkey + ".indices");
        } else {
          for (size_t k = 0; k < count; ++k) idx.push_back(static_cast<uint32_t>(k));
        }
        if (idx.size() % 3)
          throw InputError(path, pkey + ".indices", "count is not a multiple of 3");
        const uint16_t mat = material_index(prim.material);
        const uint32_t base = shared->second.first;
        for (size_t k = 0; k + 2 < idx.size(); k += 3) {
          tris.push_back({base + idx[k], base + idx[k + 1], base + idx[k + 2]});
          tri_mat.push_back(mat);
        }
        continue;
      }
      const std::vector<Eigen::Vector3f> p = rd.vec3(pos_it->second, pkey + ".attributes.POSITION");
      shared_vertices[key] = {static_cast<uint32_t>(positions.size()), p.size()};
      if (p.size() > kMaxVertices - positions.size())
        throw InputError(
            path, pkey + ".attributes.POSITION",
            "the scene's meshes add up to more than the 50,000,000 vertices rigmap reads");
      const uint32_t base = static_cast<uint32_t>(positions.size());
      for (const auto& q : p) {
        positions.push_back((lin * q.cast<double>() + off).cast<float>());
        if (!positions.back().allFinite())
          throw InputError(path, pkey + ".attributes.POSITION",
                           "a vertex is not finite after its node's transform");
      }
      std::vector<uint32_t> idx;
      if (prim.indices >= 0) {
        idx = rd.indices(prim.indices, p.size(), pkey + ".indices");
      } else {
        idx.resize(p.size());
        for (size_t k = 0; k < p.size(); ++k) idx[k] = static_cast<uint32_t>(k);
      }
      if (idx.size() % 3) throw InputError(path, pkey + ".indices", "count is not a multiple of 3");
      const uint16_t mat = material_index(prim.material);
      for (size_t k = 0; k + 2 < idx.size(); k += 3) {
        tris.push_back({base + idx[k], base + idx[k + 1], base + idx[k + 2]});
        tri_mat.push_back(mat);
      }
      for (size_t t = 0; t < prim.targets.size(); ++t) {
        const std::string tkey = pkey + ".targets[" + std::to_string(t) + "]";
        std::string name =
            t < names.size() && !names[t].empty() ? names[t] : "target" + std::to_string(t);
        auto sit = shape_of.find(name);
        if (sit == shape_of.end()) {
          sit = shape_of.emplace(name, shape_names.size()).first;
          shape_names.push_back(name);
          shape_default.push_back(t < mesh.weights.size() ? mesh.weights[t] : 0.0);
          shape_deltas.emplace_back();
        }
        auto ait = prim.targets[t].find("POSITION");
        if (ait == prim.targets[t].end()) continue;
        const std::vector<Eigen::Vector3f> d = rd.vec3(ait->second, tkey + ".POSITION");
        if (d.size() != p.size())
          throw InputError(path, tkey + ".POSITION",
                           "has " + std::to_string(d.size()) + " elements, the primitive " +
                               std::to_string(p.size()));
        for (size_t k = 0; k < d.size(); ++k) {
          const Eigen::Vector3f w = (lin * d[k].cast<double>()).cast<float>();
          if (w.cwiseAbs().maxCoeff() > options.delta_tolerance)
            shape_deltas[sit->second].emplace_back(base + static_cast<uint32_t>(k), w);
        }
      }
    }
  }
  if (tris.empty()) throw InputError(path, "", "no triangles");

  // Build the TriMesh; a face OpenMesh refuses (non-manifold) gets its own copies of its vertices.
  Rig rig;
  rig.source = path;
  rig.name = fs::path(path).stem().string();
  TriMesh& tm = rig.neutral_mesh.trimesh;
  std::vector<uint32_t> source;  // trimesh vertex -> glTF vertex
  for (size_t v = 0; v < positions.size(); ++v) {
    tm.add_vertex(TriMesh::Point(positions[v].x(), positions[v].y(), positions[v].z()));
    source.push_back(static_cast<uint32_t>(v));
  }
  std::vector<std::vector<uint32_t>> copies(positions.size());
  for (size_t f = 0; f < tris.size(); ++f) {
    const auto& t = tris[f];
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;  // degenerate index triple
    std::array<OpenMesh::VertexHandle, 3> vh;
    for (int k = 0; k < 3; ++k)
      vh[static_cast<size_t>(k)] =
          OpenMesh::VertexHandle(static_cast<int>(t[static_cast<size_t>(k)]));
    OpenMesh::FaceHandle fh = tm.add_face(vh[0], vh[1], vh[2]);
    if (!fh.is_valid()) {
      for (int k = 0; k < 3; ++k) {
        const uint32_t s = t[static_cast<size_t>(k)];
        vh[static_cast<size_t>(k)] =
            tm.add_vertex(tm.point(OpenMesh::VertexHandle(static_cast<int>(s))));
        copies[s].push_back(static_cast<uint32_t>(vh[static_cast<size_t>(k)].idx()));
        source.push_back(s);
      }
      fh = tm.add_face(vh[0], vh[1], vh[2]);
      if (!fh.is_valid())
        throw InputError(path, "triangle " + std::to_string(f), "cannot be added");
    }
    rig.neutral_mesh.face_material.push_back(tri_mat[f]);
  }
  rig.neutral_mesh.materials = materials;
  compute_normals(tm);
  for (size_t s = 0; s < shape_names.size(); ++s) {
    Blendshape b;
    b.name = shape_names[s];
    b.default_weight = shape_default[s];
    for (const auto& [v, d] : shape_deltas[s]) {
      b.vertices.push_back(v);
      b.deltas.push_back(d);
      for (uint32_t c : copies[v]) {
        b.vertices.push_back(c);
        b.deltas.push_back(d);
      }
    }
    rig.shapes.push_back(std::move(b));
  }
  rig.index();
  return rig;
}

}  // namespace rig
