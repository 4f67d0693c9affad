#include "rig/materials.h"

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>

namespace rig {

namespace {

Material entry(const char* name, std::array<float, 3> color, float specular, float shininess,
               float opacity = 1.0f, bool visible = true) {
  Material m;
  m.name = name;
  m.color = color;
  m.specular = specular;
  m.shininess = shininess;
  m.opacity = opacity;
  m.visible = visible;
  return m;
}

Material hidden(const char* name) {
  return entry(name, {0.5f, 0.5f, 0.5f}, 0.0f, 1.0f, 0.0f, false);
}

// The table documented in rig/materials.h (keep both in step).
const std::vector<Material>& table() {
  static const std::vector<Material> t = {
      entry("M_Face", {0.72f, 0.50f, 0.40f}, 0.10f, 16.0f),
      entry("M_BackHead", {0.72f, 0.50f, 0.40f}, 0.10f, 16.0f),
      entry("M_Lips", {0.62f, 0.30f, 0.28f}, 0.10f, 16.0f),
      entry("M_GumsTongue", {0.50f, 0.14f, 0.15f}, 0.30f, 40.0f),
      entry("M_Teeth", {0.86f, 0.83f, 0.74f}, 0.40f, 48.0f),
      entry("M_ScleraLeft", {0.88f, 0.86f, 0.82f}, 0.60f, 64.0f),
      entry("M_ScleraRight", {0.88f, 0.86f, 0.82f}, 0.60f, 64.0f),
      entry("M_IrisLeft", {0.22f, 0.12f, 0.06f}, 0.02f, 24.0f),
      entry("M_IrisRight", {0.22f, 0.12f, 0.06f}, 0.02f, 24.0f),
      entry("M_EyeLashes", {0.06f, 0.045f, 0.035f}, 0.0f, 8.0f, 0.3f),
      hidden("M_EyeOcclusion"),
      hidden("M_LacrimalFluid"),
      hidden("M_EyeBlend"),
  };
  return t;
}

}  // namespace

const Material* known_material(const std::string& name) {
  for (const Material& m : table())
    if (m.name == name) return &m;
  return nullptr;
}

void apply_known_materials(std::vector<Material>& materials) {
  for (Material& m : materials)
    if (const Material* k = known_material(m.name)) m = *k;
}

namespace {

using V3 = Eigen::Vector3f;

int material_index(const Mesh& mesh, const std::string& name) {
  for (size_t i = 0; i < mesh.materials.size(); ++i)
    if (mesh.materials[i].name == name) return static_cast<int>(i);
  return -1;
}

// The vertices of the faces of material `m`, sorted, unique.
std::vector<int> vertices_of(const Mesh& mesh, int m) {
  std::vector<int> out;
  if (m < 0) return out;
  const TriMesh& tm = mesh.trimesh;
  for (const auto f : tm.faces()) {
    const size_t fi = static_cast<size_t>(f.idx());
    if (fi < mesh.face_material.size() && mesh.face_material[fi] == m)
      for (const auto v : tm.fv_range(f)) out.push_back(v.idx());
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

V3 point(const Mesh& mesh, int v) {
  const auto& p = mesh.trimesh.point(OpenMesh::VertexHandle(v));
  return V3(p[0], p[1], p[2]);
}

float ramp(float x, float a, float b) { return std::clamp((x - a) / (b - a), 0.0f, 1.0f); }

void ensure_tint(Mesh& mesh) {
  if (mesh.vertex_tint.empty())
    mesh.vertex_tint.assign(mesh.trimesh.n_vertices(), {1.0f, 1.0f, 1.0f, 1.0f});
}

// One eye's iris and sclera vertices and its axis (from the iris mesh's centre to the centroid of
// its flat front disk); `found` is false when the mesh has no such eye.
struct Eye {
  std::vector<int> iris, sclera;
  V3 centre = V3::Zero(), axis = V3::UnitZ();
  bool found = false;
};

Eye eye_of(const Mesh& mesh, const std::string& side) {
  Eye eye;
  eye.iris = vertices_of(mesh, material_index(mesh, "M_Iris" + side));
  eye.sclera = vertices_of(mesh, material_index(mesh, "M_Sclera" + side));
  if (eye.iris.size() < 8 || eye.sclera.empty()) return eye;
  V3 lo = point(mesh, eye.iris[0]), hi = lo;
  for (const int v : eye.iris) {
    lo = lo.cwiseMin(point(mesh, v));
    hi = hi.cwiseMax(point(mesh, v));
  }
  eye.centre = 0.5f * (lo + hi);
  // The front disk: the iris vertices within 0.1 cm of its frontmost depth (+z faces forward).
  V3 disk = V3::Zero();
  int n = 0;
  for (const int v : eye.iris)
    if (point(mesh, v).z() > hi.z() - 0.1f) {
      disk += point(mesh, v);
      ++n;
    }
  eye.axis = (disk / static_cast<float>(n) - eye.centre).normalized();
  eye.found = true;
  return eye;
}

// The distance of vertex v from the eye's axis; `front`: whether it lies in front of the centre.
float axis_radius(const Mesh& mesh, const Eye& eye, int v, bool& front) {
  const V3 d = point(mesh, v) - eye.centre;
  front = d.dot(eye.axis) > 0.0f;
  return (d - d.dot(eye.axis) * eye.axis).norm();
}

// The painted eye reaches this far from the axis (the sclera's ramp ends at 0.65 cm).
constexpr float kEyePaintRadius = 0.7f;

void paint_eye(Mesh& mesh, const std::string& side) {
  const Eye eye = eye_of(mesh, side);
  if (!eye.found) return;
  ensure_tint(mesh);
  bool front = false;
  for (const int v : eye.sclera) {
    const float r = axis_radius(mesh, eye, v, front);
    if (front) mesh.vertex_tint[static_cast<size_t>(v)][3] = ramp(r, 0.55f, 0.65f);
  }
  for (const int v : eye.iris) {
    const float r = axis_radius(mesh, eye, v, front);
    if (!front) continue;
    const float k = 0.08f + 0.92f * ramp(r, 0.18f, 0.24f) - 0.45f * ramp(r, 0.40f, 0.56f);
    auto& t = mesh.vertex_tint[static_cast<size_t>(v)];
    t[0] = t[1] = t[2] = k;
  }
}

// The outer lip contour: iBUG-68 landmarks 48..59 of ICT-FaceKit (vertex_indices.json).
constexpr int kLipContour[] = {5708, 5695, 2081, 0, 4275, 6200, 6213, 6346, 6461, 5518, 5957, 5841};
constexpr size_t kIctFaceVertices = 9409;

// Signed distance in (x, y) to the closed polygon (negative inside).
float polygon_distance(const std::vector<Eigen::Vector2f>& poly, const Eigen::Vector2f& p) {
  float d = 1e30f;
  bool inside = false;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Eigen::Vector2f a = poly[j], b = poly[i];
    const Eigen::Vector2f e = b - a;
    const float t = std::clamp((p - a).dot(e) / e.squaredNorm(), 0.0f, 1.0f);
    d = std::min(d, (p - a - t * e).norm());
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < a.x() + (p.y() - a.y()) / (b.y() - a.y()) * e.x())
      inside = !inside;
  }
  return inside ? -d : d;
}

void paint_lips(Mesh& mesh) {
  const std::vector<float> weight = ict_lip_weights(mesh);
  if (weight.empty()) return;
  const std::array<float, 3>& skin =
      mesh.materials[static_cast<size_t>(material_index(mesh, "M_Face"))].color;
  const std::array<float, 3>& lips = known_material("M_Lips")->color;
  ensure_tint(mesh);
  for (size_t v = 0; v < weight.size(); ++v) {
    if (weight[v] <= 0.0f) continue;
    for (size_t k = 0; k < 3; ++k) {
      const float target = skin[k] > 0.0f ? lips[k] / skin[k] : 1.0f;
      mesh.vertex_tint[v][k] *= 1.0f + weight[v] * (target - 1.0f);
    }
  }
}

}  // namespace

std::vector<float> ict_lip_weights(const Mesh& mesh) {
  const int face = material_index(mesh, "M_Face");
  if (face < 0 || mesh.trimesh.n_vertices() < kIctFaceVertices) return {};
  std::vector<Eigen::Vector2f> contour;
  float min_depth = 1e30f;
  for (const int v : kLipContour) {
    const V3 p = point(mesh, v);
    contour.emplace_back(p.x(), p.y());
    min_depth = std::min(min_depth, p.z());
  }
  bool any = false;
  std::vector<float> weight(mesh.trimesh.n_vertices(), 0.0f);
  for (const int v : vertices_of(mesh, face)) {
    const V3 p = point(mesh, v);
    if (p.z() < min_depth - 1.2f) continue;
    const float w = 1.0f - ramp(polygon_distance(contour, {p.x(), p.y()}), 0.0f, 0.15f);
    weight[static_cast<size_t>(v)] = w;
    any = any || w > 0.0f;
  }
  if (!any) weight.clear();
  return weight;
}

std::vector<int> painted_eye_vertices(const Mesh& mesh) {
  std::vector<int> out;
  for (const char* side : {"Left", "Right"}) {
    const Eye eye = eye_of(mesh, side);
    if (!eye.found) continue;
    bool front = false;
    for (const std::vector<int>* part : {&eye.iris, &eye.sclera})
      for (const int v : *part)
        if (axis_radius(mesh, eye, v, front) < kEyePaintRadius && front) out.push_back(v);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

void paint_known_regions(Mesh& mesh) {
  mesh.vertex_tint.clear();
  paint_eye(mesh, "Left");
  paint_eye(mesh, "Right");
  paint_lips(mesh);
}

}  // namespace rig
