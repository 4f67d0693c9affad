#include "rig/mesh_io.h"

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <string>

#include "base/atomic_file.h"
#include "obj_subset.h"
#include "rig/error.h"
#include "rig/materials.h"

namespace fs = std::filesystem;

namespace rig {

namespace {

std::string lower_ext(const std::string& path) {
  std::string e = fs::path(path).extension().string();
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

// The most vertices a mesh may have (the ICT-FaceKit head has 26,719): a file declaring more is
// refused before anything is sized by it.
constexpr size_t kMaxVertices = 50000000;

struct ObjGroups {
  size_t vertex_lines = 0;
  std::vector<uint16_t> triangle_material;  // one per triangle (fan of each polygon)
  std::vector<std::string> names;
  std::string mtllib;
};

// Scans the OBJ text for what OpenMesh's reader does not keep usefully: the usemtl / g runs.
ObjGroups scan_obj(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "", "cannot open the file");
  ObjGroups g;
  std::map<std::string, uint16_t> index;
  bool any_usemtl = false;
  {
    std::string line;
    std::ifstream pre(path);
    while (std::getline(pre, line))
      if (line.rfind("usemtl", 0) == 0) {
        any_usemtl = true;
        break;
      }
  }
  int current = -1;
  auto use = [&](const std::string& name) {
    auto it = index.find(name);
    if (it == index.end()) {
      if (g.names.size() >= 65535) throw InputError(path, "", "more than 65535 materials");
      it = index.emplace(name, static_cast<uint16_t>(g.names.size())).first;
      g.names.push_back(name);
    }
    current = it->second;
  };
  std::string line;
  size_t lineno = 0;
  size_t texcoord_lines = 0, normal_lines = 0;
  // Face corners `v`, `v/vt`, `v//vn`, `v/vt/vn`: each index must name an element defined so far
  // (1-based, or negative counting back), checked here because OpenMesh's reader does not.
  auto check_index = [&](const std::string& text, size_t defined, const char* what) {
    if (text.empty()) return;
    long long i = 0;
    size_t used = 0;
    try {
      i = std::stoll(text, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != text.size())
      throw InputError(path, "line " + std::to_string(lineno),
                       std::string("face ") + what + " index '" + text + "' is not an integer");
    const long long n = static_cast<long long>(defined);
    if (i == 0 || i > n || i < -n)
      throw InputError(path, "line " + std::to_string(lineno),
                       std::string("face ") + what + " index " + text + " is out of range (" +
                           std::to_string(defined) + " defined before this face)");
  };
  while (std::getline(in, line)) {
    ++lineno;
    // The keyword is the first white-space-delimited word, as OpenMesh's reader takes it
    // (`stream >> keyword`): an indented ` f /1/1 3/1/1`, or `f` followed by a form feed, made
    // OpenMesh assert while a check that read the first column let it through.
    std::istringstream ls(line);
    std::string keyword;
    if (!(ls >> keyword)) continue;
    if (keyword == "v") {
      if (++g.vertex_lines > kMaxVertices)
        throw InputError(path, "line " + std::to_string(lineno),
                         "more than 50,000,000 vertices, more than rigmap reads");
    } else if (keyword == "vt") {
      ++texcoord_lines;
    } else if (keyword == "vn") {
      ++normal_lines;
    } else if (keyword == "f") {
      std::string tok;
      int n = 0;
      while (ls >> tok) {
        ++n;
        const size_t a = tok.find('/');
        if (a == 0)
          throw InputError(path, "line " + std::to_string(lineno),
                           "face corner '" + tok + "' has no vertex index");
        check_index(tok.substr(0, a), g.vertex_lines, "vertex");
        if (a != std::string::npos) {
          const size_t b = tok.find('/', a + 1);
          check_index(tok.substr(a + 1, b == std::string::npos ? std::string::npos : b - a - 1),
                      texcoord_lines, "texture coordinate");
          if (b != std::string::npos) check_index(tok.substr(b + 1), normal_lines, "normal");
        }
      }
      if (n < 3)
        throw InputError(path, "line " + std::to_string(lineno),
                         "a face needs at least 3 vertices, found " + std::to_string(n));
      if (current < 0) use("default");
      for (int k = 0; k < n - 2; ++k) g.triangle_material.push_back(static_cast<uint16_t>(current));
    } else if (keyword == "usemtl" || (!any_usemtl && keyword == "g")) {
      std::string name;
      ls >> name;
      use(name.empty() ? "default" : name);
    } else if (keyword == "mtllib") {
      ls >> g.mtllib;
    }
  }
  return g;
}

// OFF and PLY headers declare their vertex count: refuse a hostile one before OpenMesh sizes its
// arrays by it.
void check_declared_vertices(const std::string& path, const std::string& ext) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  double declared = -1;
  for (int k = 0; k < 64 && std::getline(in, line); ++k) {
    std::istringstream ss(line);
    std::string w;
    if (ext == ".ply") {
      std::string what;
      if (ss >> w >> what && w == "element" && what == "vertex") ss >> declared;
      if (line.rfind("end_header", 0) == 0) break;
    } else {  // .off: the first line that starts with a number holds "vertices faces edges"
      if (!(ss >> w) || w[0] == '#') continue;
      if (std::isdigit(static_cast<unsigned char>(w[0])) || w[0] == '-' || w[0] == '+') {
        declared = std::atof(w.c_str());
        break;
      }
      if (w.size() > 3 && w.compare(w.size() - 3, 3, "OFF") == 0 && (ss >> w)) {
        declared = std::atof(w.c_str());  // counts on the OFF line itself
        break;
      }
    }
  }
  if (declared > static_cast<double>(kMaxVertices))
    throw InputError(path, "header",
                     "declares " +
                         std::to_string(static_cast<long long>(std::min(declared, 1e18))) +
                         " vertices, expected 0..50,000,000");
}

void read_mtl(const std::string& path, std::vector<Material>& materials) {
  std::ifstream in(path);
  if (!in) return;  // colours are optional
  std::string line;
  Material* cur = nullptr;
  while (std::getline(in, line)) {
    std::istringstream ss(line);
    std::string key;
    ss >> key;
    if (key == "newmtl") {
      std::string name;
      ss >> name;
      cur = nullptr;
      for (Material& m : materials)
        if (m.name == name) cur = &m;
    } else if (cur && key == "Kd") {
      float r, g, b;
      if (ss >> r >> g >> b) cur->color = {r, g, b};
    } else if (cur && key == "Ks") {
      float r, g, b;
      if (ss >> r >> g >> b) cur->specular = (r + g + b) / 3.0f;
    } else if (cur && key == "Ns") {
      float n;
      if (ss >> n) cur->shininess = n;
    }
  }
}

// Names first, then the MTL's colours, then the table of known materials (rig/materials.h).
void read_materials(const std::string& obj_path, const std::string& mtllib,
                    const std::vector<std::string>& names, std::vector<Material>& materials) {
  for (const std::string& n : names) materials.push_back(Material{n});
  if (!mtllib.empty()) read_mtl((fs::path(obj_path).parent_path() / mtllib).string(), materials);
  apply_known_materials(materials);
}

}  // namespace

void compute_normals(TriMesh& mesh) {
  if (!mesh.has_vertex_normals()) mesh.request_vertex_normals();
  if (!mesh.has_face_normals()) mesh.request_face_normals();
  mesh.update_face_normals();
  for (auto v : mesh.vertices()) mesh.set_normal(v, TriMesh::Normal(0, 0, 0));
  for (auto f : mesh.faces()) {
    auto it = mesh.cfv_iter(f);
    const auto a = mesh.point(*it);
    const auto b = mesh.point(*++it);
    const auto c = mesh.point(*++it);
    const TriMesh::Normal n = OpenMesh::cross(b - a, c - a);  // area weighted
    for (auto v : mesh.fv_range(f)) mesh.set_normal(v, mesh.normal(v) + n);
  }
  for (auto v : mesh.vertices()) {
    TriMesh::Normal n = mesh.normal(v);
    const float len = n.norm();
    mesh.set_normal(v, len > 0.0f ? n / len : TriMesh::Normal(0, 0, 1));
  }
}

namespace {

// Checks the path and its extension; returns the lower-case extension.
std::string checked_mesh_ext(const std::string& path) {
  if (!fs::is_regular_file(path)) throw InputError(path, "", "no such mesh file");
  const std::string ext = lower_ext(path);
  if (ext != ".obj" && ext != ".ply" && ext != ".off")
    throw InputError(path, "", "unknown mesh format '" + ext + "' (expected .obj, .ply or .off)");
  return ext;
}

// What every reader does last: refuse non-finite coordinates, compute the vertex normals.
void finish_mesh(Mesh& mesh, const std::string& path) {
  for (auto v : mesh.trimesh.vertices()) {
    const auto& p = mesh.trimesh.point(v);
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
      throw InputError(path, "vertex " + std::to_string(v.idx() + 1), "coordinate is not finite");
  }
  compute_normals(mesh.trimesh);
  paint_known_regions(mesh);
}

}  // namespace

namespace detail {

bool mesh_from_obj(const ObjText& text, const std::string& path, Mesh& out) {
  Mesh mesh;
  TriMesh& tm = mesh.trimesh;
  tm.reserve(text.positions.size(), text.positions.size() + text.triangles(), text.triangles());
  for (const OpenMesh::Vec3f& p : text.positions) tm.add_vertex(p);
  std::vector<TriMesh::VertexHandle> face;
  const uint32_t* c = text.corners.data();
  for (const uint32_t n : text.polygon_sizes) {
    face.clear();
    for (uint32_t k = 0; k < n; ++k) face.emplace_back(static_cast<int>(c[k]));
    c += n;
    tm.add_face(face);
  }
  // A polygon TriMesh refused (non-manifold) leaves fewer triangles: OpenMesh's path reports it.
  if (tm.n_faces() != text.triangles() || tm.n_vertices() != text.positions.size()) return false;
  mesh.face_material = text.triangle_material;
  read_materials(path, text.mtllib, text.material_names, mesh.materials);
  finish_mesh(mesh, path);
  out = std::move(mesh);
  return true;
}

}  // namespace detail

Mesh read_mesh(const std::string& path, const std::function<void(const std::string&)>& check_read) {
  if (check_read) check_read(path);
  const std::string ext = checked_mesh_ext(path);
  if (ext == ".obj") {
    detail::ObjText text;
    Mesh mesh;
    if (detail::parse_obj_subset(path, text)) {
      // The material library is read too: check it before it is opened.
      if (check_read && !text.mtllib.empty())
        check_read((fs::path(path).parent_path() / text.mtllib).string());
      if (detail::mesh_from_obj(text, path, mesh)) return mesh;
    }
  }
  return read_mesh_with_openmesh(path, check_read);
}

Mesh read_mesh_with_openmesh(const std::string& path,
                             const std::function<void(const std::string&)>& check_read) {
  const std::string ext = checked_mesh_ext(path);
  // Rigmap's own checks first (declared sizes, face indices), then OpenMesh.
  ObjGroups g;
  if (ext == ".obj") {
    g = scan_obj(path);
    // OpenMesh reads the material library too: check it before OpenMesh opens anything.
    if (check_read && !g.mtllib.empty())
      check_read((fs::path(path).parent_path() / g.mtllib).string());
  } else
    check_declared_vertices(path, ext);
  Mesh mesh;
  OpenMesh::IO::Options opt;
  bool read = false;
  {
    // OpenMesh's readers are process-wide objects with per-read state (the OBJ reader keeps the
    // folder and the materials): one read at a time, as the folder importer reads on threads.
    static std::mutex openmesh_io;
    const std::lock_guard<std::mutex> lock(openmesh_io);
    read = OpenMesh::IO::read_mesh(mesh.trimesh, path, opt);
  }
  if (!read) throw InputError(path, "", "OpenMesh could not read the mesh");
  if (mesh.trimesh.n_faces() == 0) throw InputError(path, "", "the mesh has no faces");
  if (ext == ".obj") {
    if (g.vertex_lines != mesh.trimesh.n_vertices())
      throw InputError(path, "",
                       "the file has " + std::to_string(g.vertex_lines) +
                           " vertices but OpenMesh made " +
                           std::to_string(mesh.trimesh.n_vertices()) + " (a non-manifold mesh?)");
    if (g.triangle_material.size() != mesh.trimesh.n_faces())
      throw InputError(path, "",
                       "the faces triangulate to " + std::to_string(g.triangle_material.size()) +
                           " triangles but OpenMesh kept " +
                           std::to_string(mesh.trimesh.n_faces()) +
                           " (non-manifold or degenerate faces were dropped)");
    mesh.face_material = std::move(g.triangle_material);
    read_materials(path, g.mtllib, g.names, mesh.materials);
  } else {
    mesh.face_material.assign(mesh.trimesh.n_faces(), 0);
    mesh.materials.push_back(Material{"default"});
  }
  finish_mesh(mesh, path);
  return mesh;
}

void write_obj(const Mesh& mesh, const std::string& path) {
  const TriMesh& tm = mesh.trimesh;
  for (auto v : tm.vertices()) {
    const auto& p = tm.point(v);
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
      throw InputError(path, "vertex " + std::to_string(v.idx()), "not finite; nothing written");
  }
  rigmap::write_file_atomically(path, [&](std::ostream& out) {
    out << "# rigmap posed mesh: " << tm.n_vertices() << " vertices, " << tm.n_faces()
        << " triangles\n";
    char buf[128];
    for (auto v : tm.vertices()) {
      const auto& p = tm.point(v);
      std::snprintf(buf, sizeof buf, "v %.7g %.7g %.7g\n", p[0], p[1], p[2]);
      out << buf;
    }
    const bool normals = tm.has_vertex_normals();
    if (normals)
      for (auto v : tm.vertices()) {
        const auto& n = tm.normal(v);
        std::snprintf(buf, sizeof buf, "vn %.6g %.6g %.6g\n", n[0], n[1], n[2]);
        out << buf;
      }
    int current = -1;
    for (auto f : tm.faces()) {
      const int m = f.idx() < static_cast<int>(mesh.face_material.size())
                        ? mesh.face_material[static_cast<size_t>(f.idx())]
                        : 0;
      if (m != current && static_cast<size_t>(m) < mesh.materials.size()) {
        out << "usemtl " << mesh.materials[static_cast<size_t>(m)].name << "\n";
        current = m;
      }
      out << "f";
      for (auto v : tm.fv_range(f)) {
        if (normals)
          out << ' ' << v.idx() + 1 << "//" << v.idx() + 1;
        else
          out << ' ' << v.idx() + 1;
      }
      out << "\n";
    }
  });
}

}  // namespace rig
