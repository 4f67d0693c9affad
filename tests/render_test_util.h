#pragma once
// Procedural meshes and helpers shared by the render tests.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "render/image.h"
#include "rig/mesh.h"

namespace render_test {

// Adds a UV ellipsoid (radii rx, ry, rz around c) to `mesh` with material `material`.
inline void add_ellipsoid(rig::Mesh& mesh, const OpenMesh::Vec3f& c, const OpenMesh::Vec3f& r,
                          int rings, int segments, uint16_t material) {
  auto& tm = mesh.trimesh;
  std::vector<rig::TriMesh::VertexHandle> v;
  const auto top = tm.add_vertex(c + OpenMesh::Vec3f(0, r[1], 0));
  for (int i = 1; i < rings; ++i) {
    const float theta = static_cast<float>(M_PI) * i / rings;
    for (int j = 0; j < segments; ++j) {
      const float phi = 2.0f * static_cast<float>(M_PI) * j / segments;
      v.push_back(tm.add_vertex(c + OpenMesh::Vec3f(r[0] * std::sin(theta) * std::sin(phi),
                                                    r[1] * std::cos(theta),
                                                    r[2] * std::sin(theta) * std::cos(phi))));
    }
  }
  const auto bottom = tm.add_vertex(c + OpenMesh::Vec3f(0, -r[1], 0));
  auto at = [&](int ring, int seg) { return v[(ring - 1) * segments + (seg % segments)]; };
  auto face = [&](rig::TriMesh::VertexHandle a, rig::TriMesh::VertexHandle b,
                  rig::TriMesh::VertexHandle d) {
    tm.add_face(a, b, d);
    mesh.face_material.push_back(material);
  };
  for (int j = 0; j < segments; ++j) face(top, at(1, j), at(1, j + 1));
  for (int i = 1; i + 1 < rings; ++i) {
    for (int j = 0; j < segments; ++j) {
      face(at(i, j), at(i + 1, j), at(i + 1, j + 1));
      face(at(i, j), at(i + 1, j + 1), at(i, j + 1));
    }
  }
  for (int j = 0; j < segments; ++j) face(at(rings - 1, j), bottom, at(rings - 1, j + 1));
}

// A "head": a skin ellipsoid with two dark eyes in front (+Z), three materials.
inline rig::Mesh make_head(int rings = 24, int segments = 32) {
  rig::Mesh mesh;
  mesh.materials.push_back({"skin", {0.80f, 0.60f, 0.50f}, 0.20f, 24.0f});
  mesh.materials.push_back({"eye", {0.10f, 0.15f, 0.30f}, 0.60f, 64.0f});
  mesh.materials.push_back({"nose", {0.85f, 0.45f, 0.40f}, 0.25f, 24.0f});
  add_ellipsoid(mesh, {0, 0, 0}, {0.8f, 1.0f, 0.75f}, rings, segments, 0);
  add_ellipsoid(mesh, {-0.28f, 0.2f, 0.62f}, {0.12f, 0.12f, 0.12f}, 10, 12, 1);
  add_ellipsoid(mesh, {0.28f, 0.2f, 0.62f}, {0.12f, 0.12f, 0.12f}, 10, 12, 1);
  add_ellipsoid(mesh, {0.0f, -0.1f, 0.78f}, {0.08f, 0.16f, 0.1f}, 8, 12, 2);
  mesh.trimesh.update_normals();
  return mesh;
}

// Moves every vertex above y0 by dy (a "jaw" pose) and recomputes the normals.
inline void pose_head(rig::Mesh& mesh, float amount) {
  auto& tm = mesh.trimesh;
  for (auto vh : tm.vertices()) {
    auto p = tm.point(vh);
    if (p[1] < -0.2f) p[1] -= amount * (-0.2f - p[1]);
    p[0] *= 1.0f + 0.1f * amount * std::max(0.0f, p[1]);
    tm.set_point(vh, p);
  }
  tm.update_normals();
}

// The standard output of the shell command `cmd` ("" when it cannot start); `trim`: without the
// trailing line breaks.
inline std::string command_output(const std::string& cmd, bool trim = false) {
  std::string out;
  std::FILE* f = popen(cmd.c_str(), "r");
  if (!f) return out;
  char buf[4096];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) out.append(buf, n);
  pclose(f);
  while (trim && !out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}

// A test card: a gradient with a moving bar, different for every frame `t`.
inline render::Image card(int w, int h, int t) {
  render::Image image(w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      uint8_t* p = image.pixel(x, y);
      p[0] = static_cast<uint8_t>(255 * x / std::max(1, w - 1));
      p[1] = static_cast<uint8_t>(255 * y / std::max(1, h - 1));
      p[2] = (x / 8 == t % (w / 8)) ? 255 : 40;
      p[3] = 255;
    }
  }
  return image;
}

inline std::string output_dir(const std::string& sub) {
  const std::string dir = std::string(RIGMAP_TEST_OUTPUT) + "/render/" + sub;
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace render_test
