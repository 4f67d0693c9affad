#include "rig/compact_actor.h"

#include <Eigen/Core>
#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModNormalFlippingT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <thread>
#include <vector>

#include "base/atomic_file.h"
#include "compact_head.h"
#include "rig/error.h"
#include "rig/materials.h"
#include "rig/mesh_io.h"

namespace fs = std::filesystem;

namespace rig {

namespace {

// ARKit name -> the ICT shapes whose deltas it sums.
std::vector<std::pair<std::string, std::vector<std::string>>> arkit_shapes() {
  const char* const sided[] = {
      "browDown",       "browOuterUp", "cheekSquint", "eyeBlink",     "eyeLookDown",  "eyeLookIn",
      "eyeLookOut",     "eyeLookUp",   "eyeSquint",   "eyeWide",      "mouthDimple",  "mouthFrown",
      "mouthLowerDown", "mouthPress",  "mouthSmile",  "mouthStretch", "mouthUpperUp", "noseSneer"};
  const char* const single[] = {
      "jawForward",     "jawLeft",         "jawOpen",        "jawRight",   "mouthClose",
      "mouthFunnel",    "mouthLeft",       "mouthPucker",    "mouthRight", "mouthRollLower",
      "mouthRollUpper", "mouthShrugLower", "mouthShrugUpper"};
  std::vector<std::pair<std::string, std::vector<std::string>>> out;
  for (const char* s : sided) {
    out.push_back({std::string(s) + "Left", {std::string(s) + "_L"}});
    out.push_back({std::string(s) + "Right", {std::string(s) + "_R"}});
  }
  for (const char* s : single) out.push_back({s, {s}});
  out.push_back({"browInnerUp", {"browInnerUp_L", "browInnerUp_R"}});
  out.push_back({"cheekPuff", {"cheekPuff_L", "cheekPuff_R"}});
  return out;
}

double rounded(double x) { return std::round(x * 1e4) / 1e4; }

}  // namespace

void make_compact_actor(const std::string& ict_dir, const std::string& out_dir,
                        const CompactActorOptions& options) {
  using namespace compact_detail;
  const std::string neutral_path = (fs::path(ict_dir) / "generic_neutral_mesh.obj").string();
  const Mesh ict = read_mesh(neutral_path);
  const CompactHead head = decimate_ict_head(ict, neutral_path, options.target_vertices);
  const Mesh& out = head.mesh;
  fs::create_directories(out_dir);
  write_obj(out, (fs::path(out_dir) / "ict-actor.obj").string());

  nlohmann::ordered_json rig;
  rig["format"] = "rigmap-rig";
  rig["version"] = 1;
  rig["name"] = "ict-actor";
  rig["description"] =
      "builtin:ict-actor, a human actor: ICT-FaceKit (MIT, LICENSE beside this file) decimated "
      "to " +
      std::to_string(out.trimesh.n_vertices()) +
      " vertices (its lips as faces of their own, M_Lips) with its ARKit-named expression shapes "
      "carried over by vertex correspondence "
      "(rig/compact_actor.h; made by `make actor`).";
  rig["neutral"] = "ict-actor.obj";
  const auto table = arkit_shapes();
  std::vector<std::string> files;
  for (const auto& entry : table)
    for (const std::string& s : entry.second) files.push_back(s);
  const std::vector<std::vector<Eigen::Vector3d>> moved =
      read_ict_offsets(ict_dir, files, ict.trimesh, head.original);
  nlohmann::ordered_json shapes = nlohmann::ordered_json::array();
  size_t file = 0;
  for (const auto& [name, sources] : table) {
    std::vector<Eigen::Vector3d> delta(head.original.size(), Eigen::Vector3d::Zero());
    for (size_t k = 0; k < sources.size(); ++k, ++file)
      for (size_t v = 0; v < delta.size(); ++v) delta[v] += moved[file][v];
    shapes.push_back(sparse_shape_json(name, delta));
  }
  rig["shapes"] = shapes;
  rigmap::write_file_atomically((fs::path(out_dir) / "ict-actor.rig.json").string(),
                                [&](std::ostream& os) { os << rig.dump() << "\n"; });
}

namespace compact_detail {

CompactHead decimate_ict_head(const Mesh& ict, const std::string& neutral_path,
                              size_t target_vertices) {
  const TriMesh& src = ict.trimesh;
  // The lips become faces of their own: the skin's faces whose corners' mean lip weight (the
  // region rig/materials.h paints on the full mesh) is at least 0.5 take M_Lips, added after
  // ICT's materials.
  const std::vector<float> lip = ict_lip_weights(ict);
  if (lip.empty())
    throw InputError(neutral_path, "", "no lip region (M_Face and ICT's lip landmarks) found");
  std::vector<Material> materials = ict.materials;
  uint16_t skin = 0;
  while (materials[skin].name != "M_Face") ++skin;
  const auto lips = static_cast<uint16_t>(materials.size());
  materials.push_back(*known_material("M_Lips"));

  // The kept faces (drawn materials) into a fresh mesh that remembers each vertex's ICT index.
  TriMesh tm;
  OpenMesh::VPropHandleT<int> original;
  OpenMesh::FPropHandleT<int> material;
  tm.add_property(original);
  tm.add_property(material);
  std::vector<int> new_index(src.n_vertices(), -1);
  for (const auto f : src.faces()) {
    uint16_t m = ict.face_material[static_cast<size_t>(f.idx())];
    if (!ict.materials[m].visible) continue;
    std::vector<TriMesh::VertexHandle> corners;
    float lip_sum = 0.0f;
    for (const auto v : src.fv_range(f)) {
      lip_sum += lip[static_cast<size_t>(v.idx())];
      int& k = new_index[static_cast<size_t>(v.idx())];
      if (k < 0) {
        const TriMesh::VertexHandle h = tm.add_vertex(src.point(v));
        tm.property(original, h) = v.idx();
        k = h.idx();
      }
      corners.push_back(TriMesh::VertexHandle(k));
    }
    if (m == skin && lip_sum >= 0.5f * static_cast<float>(corners.size())) m = lips;
    const TriMesh::FaceHandle nf = tm.add_face(corners);
    if (nf.is_valid()) tm.property(material, nf) = m;
  }
  tm.request_vertex_status();
  tm.request_edge_status();
  tm.request_halfedge_status();
  tm.request_face_status();
  tm.update_face_normals();
  // The eyes' painted fronts (pupil, limbal ring, clear cornea) keep every vertex: decimated, the
  // flat iris disk loses the rings its painting needs.
  for (const int v : painted_eye_vertices(ict)) {
    const int k = new_index[static_cast<size_t>(v)];
    if (k >= 0) tm.status(TriMesh::VertexHandle(k)).set_locked(true);
  }
  // The lips' outline is a feature: the decimater moves no vertex off it, so it stays a line of
  // the full mesh's edges rather than a zigzag across the coarser triangles.
  for (const auto e : tm.edges()) {
    if (tm.is_boundary(e)) continue;
    const auto h = tm.halfedge_handle(e, 0);
    const bool a = tm.property(material, tm.face_handle(h)) == lips;
    const bool b = tm.property(material, tm.opposite_face_handle(h)) == lips;
    if (a == b) continue;
    tm.status(e).set_feature(true);
    tm.status(tm.from_vertex_handle(h)).set_feature(true);
    tm.status(tm.to_vertex_handle(h)).set_feature(true);
  }
  {
    OpenMesh::Decimater::DecimaterT<TriMesh> decimater(tm);
    OpenMesh::Decimater::ModQuadricT<TriMesh>::Handle quadric;
    OpenMesh::Decimater::ModNormalFlippingT<TriMesh>::Handle flipping;
    decimater.add(quadric);
    decimater.add(flipping);
    decimater.module(quadric).unset_max_err();
    decimater.initialize();
    decimater.decimate_to(target_vertices);
  }
  tm.garbage_collection();

  Mesh out;
  out.materials = materials;
  for (const auto v : tm.vertices()) out.trimesh.add_vertex(tm.point(v));
  for (const auto f : tm.faces()) {
    std::vector<TriMesh::VertexHandle> corners;
    for (const auto v : tm.fv_range(f)) corners.emplace_back(v.idx());
    out.trimesh.add_face(corners);
    out.face_material.push_back(static_cast<uint16_t>(tm.property(material, f)));
  }
  compute_normals(out.trimesh);

  CompactHead head;
  head.mesh = std::move(out);
  head.original.reserve(tm.n_vertices());
  for (const auto v : tm.vertices()) head.original.push_back(tm.property(original, v));
  return head;
}

std::vector<std::vector<Eigen::Vector3d>> read_ict_offsets(const std::string& ict_dir,
                                                           const std::vector<std::string>& files,
                                                           const TriMesh& neutral,
                                                           const std::vector<int>& at) {
  std::vector<std::vector<Eigen::Vector3d>> moved(files.size());
  std::vector<std::exception_ptr> failed(files.size());
  std::atomic<size_t> next{0};
  auto work = [&]() {
    for (size_t i = next++; i < files.size(); i = next++) {
      try {
        const std::string path = (fs::path(ict_dir) / (files[i] + ".obj")).string();
        const Mesh shape = read_mesh(path);
        if (shape.trimesh.n_vertices() != neutral.n_vertices())
          throw InputError(path, "",
                           "has " + std::to_string(shape.trimesh.n_vertices()) +
                               " vertices, the neutral " + std::to_string(neutral.n_vertices()));
        moved[i].resize(at.size());
        for (size_t k = 0; k < at.size(); ++k) {
          const OpenMesh::VertexHandle o(at[k]);
          const auto d = shape.trimesh.point(o) - neutral.point(o);
          moved[i][k] = Eigen::Vector3d(d[0], d[1], d[2]);
        }
      } catch (...) {
        failed[i] = std::current_exception();
      }
    }
  };
  {
    const unsigned n = std::max(1u, std::min(4u, std::thread::hardware_concurrency()));
    std::vector<std::thread> threads;
    for (unsigned t = 0; t < n; ++t) threads.emplace_back(work);
    for (std::thread& t : threads) t.join();
  }
  for (const std::exception_ptr& e : failed)
    if (e) std::rethrow_exception(e);
  return moved;
}

nlohmann::ordered_json sparse_shape_json(const std::string& name,
                                         const std::vector<Eigen::Vector3d>& delta) {
  nlohmann::ordered_json vertices = nlohmann::ordered_json::array();
  nlohmann::ordered_json deltas = nlohmann::ordered_json::array();
  for (size_t v = 0; v < delta.size(); ++v) {
    if (delta[v].cwiseAbs().maxCoeff() < 5e-4) continue;
    vertices.push_back(v);
    deltas.push_back({rounded(delta[v].x()), rounded(delta[v].y()), rounded(delta[v].z())});
  }
  return {{"name", name}, {"vertices", vertices}, {"deltas", deltas}};
}

}  // namespace compact_detail

}  // namespace rig
