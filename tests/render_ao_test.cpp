// The baked ambient occlusion (render/occlusion.h) and the studio look that shows it
// (render/look.h): open on a convex sphere, darker inside a cup than outside, the same bits on
// every run and thread count, kept in the cache folder and rebaked for a changed mesh; the flat
// look ignores it, the studio look darkens the frame with it.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>

#include "base/error.h"
#include "base/parallel.h"
#include "render/camera.h"
#include "render/gl_context.h"
#include "render/look.h"
#include "render/occlusion.h"
#include "render/renderer.h"
#include "render_test_util.h"
#include "rig/rig.h"

namespace fs = std::filesystem;

namespace {

// A square grid of n x n quads from `corner` along `u` and `v`, facing u x v.
void add_grid(rig::Mesh& mesh, const OpenMesh::Vec3f& corner, const OpenMesh::Vec3f& u,
              const OpenMesh::Vec3f& v, int n, std::vector<int>* vertices = nullptr) {
  auto& tm = mesh.trimesh;
  std::vector<rig::TriMesh::VertexHandle> h;
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      h.push_back(tm.add_vertex(corner + u * (float(i) / n) + v * (float(j) / n)));
      if (vertices) vertices->push_back(h.back().idx());
    }
  }
  auto at = [&](int i, int j) { return h[static_cast<size_t>(j * (n + 1) + i)]; };
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      tm.add_face(at(i, j), at(i + 1, j), at(i + 1, j + 1));
      tm.add_face(at(i, j), at(i + 1, j + 1), at(i, j + 1));
      mesh.face_material.push_back(0);
      mesh.face_material.push_back(0);
    }
  }
}

rig::Mesh sphere() {
  rig::Mesh mesh;
  mesh.materials.push_back({});
  render_test::add_ellipsoid(mesh, {0, 0, 0}, {1, 1, 1}, 24, 32, 0);
  mesh.trimesh.update_normals();
  return mesh;
}

float mean_of(const std::vector<float>& values, const std::vector<int>& vertices) {
  double sum = 0;
  for (const int v : vertices) sum += values[static_cast<size_t>(v)];
  return static_cast<float>(sum / vertices.size());
}

const rig::Rig& character() {
  static const rig::Rig rig = rig::load_rig("builtin:ict-character");
  return rig;
}

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(RIGMAP_TEST_OUTPUT) / "render_ao" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

}  // namespace

TEST(AmbientOcclusion, AConvexSphereIsOpenEverywhere) {
  const std::vector<float> ao = render::bake_occlusion(sphere());
  ASSERT_EQ(ao.size(), sphere().trimesh.n_vertices());
  for (size_t v = 0; v < ao.size(); ++v) EXPECT_GE(ao[v], 0.99f) << "vertex " << v;
}

TEST(AmbientOcclusion, TheInsideOfACupIsDarkerThanItsOutside) {
  // An open box 1 wide and 0.6 deep: the inner walls and floor face in, the outer ones out.
  rig::Mesh mesh;
  mesh.materials.push_back({});
  std::vector<int> inner_floor, outer_walls;
  const int n = 8;
  using V = OpenMesh::Vec3f;
  // Inside (normals towards the box's middle).
  add_grid(mesh, V(0, 0, 0), V(0, 0, 1), V(1, 0, 0), n, &inner_floor);  // floor, +y
  add_grid(mesh, V(0, 0, 0), V(0, 0.6f, 0), V(0, 0, 1), n);             // x = 0, +x
  add_grid(mesh, V(1, 0, 0), V(0, 0, 1), V(0, 0.6f, 0), n);             // x = 1, -x
  add_grid(mesh, V(0, 0, 0), V(1, 0, 0), V(0, 0.6f, 0), n);             // z = 0, +z
  add_grid(mesh, V(0, 0, 1), V(0, 0.6f, 0), V(1, 0, 0), n);             // z = 1, -z
  // Outside, 0.05 further out (normals away from it).
  const float o = 0.05f;
  add_grid(mesh, V(-o, -o, -o), V(1 + 2 * o, 0, 0), V(0, 0, 1 + 2 * o), n);  // floor, -y
  add_grid(mesh, V(-o, -o, -o), V(0, 0, 1 + 2 * o), V(0, 0.6f + o, 0), n, &outer_walls);
  add_grid(mesh, V(1 + o, -o, -o), V(0, 0.6f + o, 0), V(0, 0, 1 + 2 * o), n, &outer_walls);
  add_grid(mesh, V(-o, -o, -o), V(0, 0.6f + o, 0), V(1 + 2 * o, 0, 0), n, &outer_walls);
  add_grid(mesh, V(-o, -o, 1 + o), V(1 + 2 * o, 0, 0), V(0, 0.6f + o, 0), n, &outer_walls);
  mesh.trimesh.update_normals();
  const std::vector<float> ao = render::bake_occlusion(mesh);
  const float inside = mean_of(ao, inner_floor), outside = mean_of(ao, outer_walls);
  EXPECT_LT(inside, 0.85f);
  EXPECT_GT(outside, 0.95f);
  EXPECT_LT(inside + 0.1f, outside);
  // The floor's middle sees the least sky.
  const int middle = inner_floor[static_cast<size_t>((n / 2) * (n + 1) + n / 2)];
  const int corner = inner_floor.front();
  EXPECT_LT(ao[static_cast<size_t>(corner)], ao[static_cast<size_t>(middle)]);
  std::printf("cup: inside floor %.3f (corner %.3f, middle %.3f), outer walls %.3f\n", inside,
              ao[static_cast<size_t>(corner)], ao[static_cast<size_t>(middle)], outside);
}

TEST(AmbientOcclusion, HiddenPartsNeitherOccludeNorDarken) {
  rig::Mesh mesh = sphere();
  mesh.materials.front().visible = false;
  const std::vector<float> ao = render::bake_occlusion(mesh);
  for (const float x : ao) EXPECT_EQ(x, 1.0f);
}

TEST(AmbientOcclusion, SameBitsOnEveryRunAndThreadCount) {
  const rig::Mesh& mesh = character().neutral();
  rigmap::set_worker_threads(1);
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<float> one = render::bake_occlusion(mesh);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  rigmap::set_worker_threads(4);
  const std::vector<float> four = render::bake_occlusion(mesh);
  const std::vector<float> again = render::bake_occlusion(mesh);
  rigmap::set_worker_threads(0);
  ASSERT_EQ(one.size(), mesh.trimesh.n_vertices());
  ASSERT_EQ(four.size(), one.size());
  EXPECT_EQ(std::memcmp(one.data(), four.data(), one.size() * sizeof(float)), 0);
  EXPECT_EQ(std::memcmp(four.data(), again.data(), one.size() * sizeof(float)), 0);
  // A face has places the sky does not reach (the mouth's inside, the eye sockets) and open
  // ones (the forehead).
  EXPECT_LT(*std::min_element(one.begin(), one.end()), 0.3f);
  EXPECT_GT(*std::max_element(one.begin(), one.end()), 0.95f);
  RecordProperty("bake_seconds_one_thread", std::to_string(seconds));
  std::printf("builtin:ict-character: %zu vertices baked in %.2f s on 1 thread\n", one.size(),
              seconds);
}

TEST(AmbientOcclusion, TheCacheIsReadOnTheSecondLoadAndAChangedMeshIsANewEntry) {
  const fs::path dir = scratch("cache");
  const rig::Rig& rig = character();
  const render::NeutralOcclusion first = render::neutral_occlusion(rig, dir.string());
  EXPECT_EQ(first.from, render::NeutralOcclusion::From::baked);
  ASSERT_TRUE(fs::exists(first.cache_file)) << first.cache_file;
  EXPECT_EQ(fs::path(first.cache_file).parent_path(), dir);
  const render::NeutralOcclusion second = render::neutral_occlusion(rig, dir.string());
  EXPECT_EQ(second.from, render::NeutralOcclusion::From::cache_file);
  EXPECT_EQ(second.cache_file, first.cache_file);
  EXPECT_EQ(second.values, first.values);

  rig::Rig changed = rig;
  auto& tm = changed.neutral_mesh.trimesh;
  tm.point(rig::TriMesh::VertexHandle(0)) += OpenMesh::Vec3f(0.0f, 0.01f, 0.0f);
  const render::NeutralOcclusion third = render::neutral_occlusion(changed, dir.string());
  EXPECT_EQ(third.from, render::NeutralOcclusion::From::baked);
  EXPECT_NE(third.cache_file, first.cache_file);

  // A truncated entry is not read: baked again and rewritten whole.
  fs::resize_file(first.cache_file, 20);
  const render::NeutralOcclusion fourth = render::neutral_occlusion(rig, dir.string());
  EXPECT_EQ(fourth.from, render::NeutralOcclusion::From::baked);
  EXPECT_EQ(fourth.values, first.values);
  EXPECT_EQ(render::neutral_occlusion(rig, dir.string()).from,
            render::NeutralOcclusion::From::cache_file);
}

TEST(AmbientOcclusion, WithoutACacheFolderTheProcessKeepsTheBake) {
  const rig::Rig rig = rig::load_rig("builtin:character");
  const char* saved = std::getenv("RIGMAP_CACHE_DIR");
  const std::string restore = saved ? saved : "";
  unsetenv("RIGMAP_CACHE_DIR");
  const render::NeutralOcclusion first = render::neutral_occlusion(rig);
  const render::NeutralOcclusion second = render::neutral_occlusion(rig);
  if (saved) setenv("RIGMAP_CACHE_DIR", restore.c_str(), 1);
  EXPECT_TRUE(first.cache_file.empty());
  EXPECT_EQ(second.from, render::NeutralOcclusion::From::memory);
  EXPECT_EQ(second.values, first.values);
}

TEST(LookStyle, NamesParseAndABadOneIsNamed) {
  EXPECT_EQ(render::parse_look_style("flat"), render::LookStyle::flat);
  EXPECT_EQ(render::parse_look_style("studio"), render::LookStyle::studio);
  EXPECT_STREQ(render::look_style_name(render::LookStyle::studio), "studio");
  EXPECT_FALSE(render::look_of(render::LookStyle::flat).studio);
  EXPECT_TRUE(render::look_of(render::LookStyle::studio).studio);
  try {
    render::parse_look_style("shiny");
    FAIL() << "no error";
  } catch (const rigmap::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("shiny"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("studio or flat"), std::string::npos) << e.what();
  }
}

TEST(StudioLook, TheFlatLookIgnoresTheOcclusionAndTheStudioLookDarkensWithIt) {
  render::GlContext gl;
  const rig::Rig& rig = character();
  const rig::Mesh& mesh = rig.neutral();
  const render::Camera camera = render::frame_camera(mesh, 1.0f, {});
  render::Renderer plain(gl, {128, 128, 4});
  const render::Image flat = plain.render(mesh, camera, render::Look{});
  const std::vector<float> ao = render::bake_occlusion(mesh);

  render::Renderer with(gl, {128, 128, 4});
  with.set_occlusion(ao);
  EXPECT_EQ(with.render(mesh, camera, render::Look{}).pixels, flat.pixels);
  const render::Image studio = with.render(mesh, camera, render::studio_look());
  EXPECT_NE(studio.pixels, flat.pixels);

  // The same studio look with every vertex open is brighter where the face is closed in.
  render::Renderer open(gl, {128, 128, 4});
  open.set_occlusion(std::vector<float>(ao.size(), 1.0f));
  const render::Image unoccluded = open.render(mesh, camera, render::studio_look());
  long darker = 0, brighter = 0;
  for (size_t i = 0; i < studio.pixels.size(); i += 4) {
    const int a = studio.pixels[i] + studio.pixels[i + 1] + studio.pixels[i + 2];
    const int b = unoccluded.pixels[i] + unoccluded.pixels[i + 1] + unoccluded.pixels[i + 2];
    darker += a < b;
    brighter += a > b;
  }
  EXPECT_GT(darker, 200);
  EXPECT_EQ(brighter, 0);

  render::Renderer wrong(gl, {64, 64, 1});
  wrong.set_occlusion(std::vector<float>(3, 1.0f));
  EXPECT_THROW(wrong.render(mesh, camera, render::studio_look()), std::invalid_argument);
}
