// rigmap's own OBJ parser against OpenMesh's reader: the same meshes bit for bit (coordinates,
// triangles and their half-edge structure, normals, materials) on the test meshes, on hand-made
// files that use every part of the subset, on files outside it (read through OpenMesh), and on
// the ICT-FaceKit set, whose folder import is compared with one built through OpenMesh; and the
// rig cache: cached and uncached rigs bit for bit, keys that follow the contents, damaged cache
// files, eight processes loading at once.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "rig/error.h"
#include "rig/mesh_io.h"
#include "rig/rig_io.h"
// The parser itself, to show which files it takes (a private header of rig/).
#include "../rig/src/obj_subset.h"

namespace fs = std::filesystem;

namespace {

const std::string kData = std::string(RIGMAP_TEST_DATA) + "/rig";
const std::string kIct = std::string(RIGMAP_SHARED_DATA) + "/ict-facekit";

std::string write_text(const std::string& name, const std::string& text) {
  const fs::path d = fs::path(RIGMAP_TEST_OUTPUT) / "obj_reader";
  fs::create_directories(d);
  const std::string p = (d / name).string();
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Every part of the mesh the rest of rigmap can see, compared exactly.
void expect_identical(const rig::Mesh& a, const rig::Mesh& b, const std::string& what) {
  const rig::TriMesh& x = a.trimesh;
  const rig::TriMesh& y = b.trimesh;
  ASSERT_EQ(x.n_vertices(), y.n_vertices()) << what;
  ASSERT_EQ(x.n_faces(), y.n_faces()) << what;
  ASSERT_EQ(x.n_halfedges(), y.n_halfedges()) << what;
  size_t differing = 0;
  for (auto v : x.vertices()) {
    for (int k = 0; k < 3; ++k) {
      differing += !same_bits(x.point(v)[k], y.point(v)[k]);
      differing += !same_bits(x.normal(v)[k], y.normal(v)[k]);
    }
    differing += x.halfedge_handle(v) != y.halfedge_handle(v);
  }
  for (auto f : x.faces()) {
    differing += x.halfedge_handle(f) != y.halfedge_handle(f);
    for (int k = 0; k < 3; ++k) differing += !same_bits(x.normal(f)[k], y.normal(f)[k]);
  }
  for (auto h : x.halfedges())
    differing += x.to_vertex_handle(h) != y.to_vertex_handle(h) ||
                 x.next_halfedge_handle(h) != y.next_halfedge_handle(h) ||
                 x.face_handle(h) != y.face_handle(h);
  EXPECT_EQ(differing, 0u) << what;
  EXPECT_EQ(a.face_material, b.face_material) << what;
  ASSERT_EQ(a.materials.size(), b.materials.size()) << what;
  for (size_t m = 0; m < a.materials.size(); ++m) {
    EXPECT_EQ(a.materials[m].name, b.materials[m].name) << what;
    EXPECT_EQ(a.materials[m].color, b.materials[m].color) << what;
    EXPECT_EQ(a.materials[m].specular, b.materials[m].specular) << what;
    EXPECT_EQ(a.materials[m].shininess, b.materials[m].shininess) << what;
  }
}

// Whether rigmap's own parser takes the file (else read_mesh hands it to OpenMesh).
bool in_subset(const std::string& path) {
  rig::detail::ObjText t;
  return rig::detail::parse_obj_subset(path, t);
}

void expect_same_as_openmesh(const std::string& path) {
  expect_identical(rig::read_mesh(path), rig::read_mesh_with_openmesh(path), path);
}

// The message of the InputError `f` throws ("" when none).
template <typename F>
std::string error_of(F f) {
  try {
    f();
  } catch (const rig::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(RigObjReader, TestMeshesMatchOpenMesh) {
  for (const char* name : {"objset/neutral.obj", "objset/up.obj", "objset/wide.obj",
                           "bad/bad_count.obj", "bad/bad_face.obj"}) {
    EXPECT_TRUE(in_subset(kData + "/" + name)) << name;
    expect_same_as_openmesh(kData + "/" + name);
  }
}

TEST(RigObjReader, EverySubsetFeatureMatchesOpenMesh) {
  // Negative and mixed corner forms, a pentagon, groups without usemtl, o / s lines, comments,
  // tabs, CRLF endings, trailing blanks, exponents, no final newline.
  const std::string groups =
      "# comment\r\no thing\r\nv 0 0 0\r\nv 1.0 0 0\r\nv 1 1e0 0 \r\nv 0 1 -0.0\r\n"
      "v\t2.5E-1 -1.25 .5\r\nv 3 0 0\r\nv 3 1 0\r\nvt 0 0\r\nvt 1 0 0\r\nvt 1 1\r\n"
      "vn 0 0 1\r\ng left\r\ns 1\r\nf 1/1/1 2/2/1 3/3/1 4/1/1\r\ng right\r\n"
      "f -3//1 -2//-1 -1//1\r\nv 4 0 0\nv 5 0 0\nv 5 1 1\ng\r\nf 8/-1 9/-2 10/-3\r\n"
      "s off\r\nv 0 0 2\nv 1 0 2\nv 2 1 2\nv 1 2 2\nv 0 1 2\nf -5 -4 -3 -2 -1";
  EXPECT_TRUE(in_subset(write_text("groups.obj", groups)));
  expect_same_as_openmesh(write_text("groups.obj", groups));
  const rig::Mesh g = rig::read_mesh(write_text("groups.obj", groups));
  EXPECT_EQ(g.trimesh.n_faces(), 2u + 1u + 1u + 3u);
  ASSERT_EQ(g.materials.size(), 3u);
  EXPECT_EQ(g.materials[2].name, "default");
  EXPECT_EQ(g.face_material, (std::vector<uint16_t>{0, 0, 1, 2, 2, 2, 2}));
  // With a usemtl line the g lines name no material; a face before any is "default".
  const std::string mtl =
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\ng skin\nusemtl a\nf 1 3 4\nusemtl\nf 2 4 3\n";
  EXPECT_TRUE(in_subset(write_text("usemtl.obj", mtl)));
  expect_same_as_openmesh(write_text("usemtl.obj", mtl));
  const rig::Mesh m = rig::read_mesh(write_text("usemtl.obj", mtl));
  ASSERT_EQ(m.materials.size(), 2u);
  EXPECT_EQ(m.materials[0].name, "default");
  EXPECT_EQ(m.materials[1].name, "a");
  EXPECT_EQ(m.face_material, (std::vector<uint16_t>{0, 1, 0}));
}

TEST(RigObjReader, FilesOutsideTheSubsetAreReadByOpenMesh) {
  const std::string quad = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n";
  for (const std::string& text : {
           quad + "f 1 2 3 4\nl 1 2\n",                                // another keyword
           quad + "v +2 0 0\nf 1 2 3 4\n",                             // a '+' sign
           quad + "  f 1 2 3\nf 1 3 4\n",                              // leading white space
           std::string("v 0 0 0 1 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\n"),  // a vertex colour
       }) {
    EXPECT_FALSE(in_subset(write_text("outside.obj", text))) << text;
    expect_same_as_openmesh(write_text("outside.obj", text));
  }
}

TEST(RigObjReader, BadInputKeepsOpenMeshPathMessages) {
  const std::string tri = "v 0 0 0\nv 1 0 0\nv 1 1 0\n";
  for (const std::string& text :
       {tri + "f 1 2 4\n", tri + "f 1 2\n", tri + "f 1/1 2 3\n", tri + "f 1 x 3\n",
        tri + "vt 1\nf 1 2 3\n", tri, tri + "v 0 1 0\nf 1 2 2 3 4\n"}) {
    const std::string p = write_text("bad.obj", text);
    const std::string ours = error_of([&] { rig::read_mesh(p); });
    EXPECT_NE(ours, "") << text;
    EXPECT_EQ(ours, error_of([&] { rig::read_mesh_with_openmesh(p); })) << text;
  }
}

TEST(RigObjReader, IctMeshesMatchOpenMesh) {
  if (!fs::is_directory(kIct)) GTEST_SKIP() << "needs " << kIct;
  std::vector<fs::path> objs;
  for (const auto& e : fs::directory_iterator(kIct))
    if (e.path().extension() == ".obj") objs.push_back(e.path());
  std::sort(objs.begin(), objs.end());
  ASSERT_GE(objs.size(), 58u);
  // Every file of the set would take ~10 s through OpenMesh: the neutral and every 8th shape.
  for (size_t i = 0; i < objs.size(); ++i)
    if (objs[i].stem().string().find("neutral") != std::string::npos || i % 8 == 0) {
      EXPECT_TRUE(in_subset(objs[i].string())) << objs[i];
      expect_same_as_openmesh(objs[i].string());
    }
}

TEST(RigObjReader, IctFolderImportMatchesOpenMeshBuiltRig) {
  if (!fs::is_directory(kIct)) GTEST_SKIP() << "needs " << kIct;
  const rig::Rig fast = rig::import_obj_folder(kIct);
  const rig::Mesh neutral = rig::read_mesh_with_openmesh(kIct + "/generic_neutral_mesh.obj");
  expect_identical(fast.neutral_mesh, neutral, "neutral");
  ASSERT_EQ(fast.shapes.size(), 57u);
  for (size_t i = 0; i < fast.shapes.size(); i += 7) {
    const std::string p = kIct + "/" + fast.shapes[i].name + ".obj";
    const rig::Blendshape ref =
        rig::blendshape_from_meshes(fast.shapes[i].name, neutral, rig::read_mesh_with_openmesh(p),
                                    p, rig::LoadOptions{}.delta_tolerance);
    EXPECT_EQ(fast.shapes[i].vertices, ref.vertices) << p;
    ASSERT_EQ(fast.shapes[i].deltas.size(), ref.deltas.size()) << p;
    size_t differing = 0;
    for (size_t k = 0; k < ref.deltas.size(); ++k)
      for (int c = 0; c < 3; ++c)
        differing += !same_bits(fast.shapes[i].deltas[k][c], ref.deltas[k][c]);
    EXPECT_EQ(differing, 0u) << p;
  }
}

TEST(RigObjReader, ShapeWithOtherFacesKeepsTheFolderError) {
  // A shape in the subset whose faces differ from the neutral's: the same error as before.
  const fs::path d = fs::path(RIGMAP_TEST_OUTPUT) / "obj_reader" / "faces_differ";
  fs::create_directories(d);
  fs::copy_file(kData + "/objset/neutral.obj", d / "neutral.obj",
                fs::copy_options::overwrite_existing);
  fs::copy_file(kData + "/bad/bad_face.obj", d / "bad_face.obj",
                fs::copy_options::overwrite_existing);
  const std::string e = error_of([&] { rig::import_obj_folder(d.string()); });
  EXPECT_NE(e.find("uses vertex 4 where the neutral uses vertex 3"), std::string::npos) << e;
}

// Shapes compared exactly (names, vertices, delta bits).
void expect_same_shapes(const rig::Rig& a, const rig::Rig& b) {
  EXPECT_EQ(a.parameter_names(), b.parameter_names());
  ASSERT_EQ(a.shapes.size(), b.shapes.size());
  for (size_t i = 0; i < a.shapes.size(); ++i) {
    EXPECT_EQ(a.shapes[i].name, b.shapes[i].name);
    EXPECT_EQ(a.shapes[i].vertices, b.shapes[i].vertices) << a.shapes[i].name;
    ASSERT_EQ(a.shapes[i].deltas.size(), b.shapes[i].deltas.size());
    EXPECT_EQ(std::memcmp(a.shapes[i].deltas.data(), b.shapes[i].deltas.data(),
                          a.shapes[i].deltas.size() * sizeof(Eigen::Vector3f)),
              0)
        << a.shapes[i].name;
  }
}

// A fresh, empty folder under the test output.
std::string fresh_dir(const std::string& name) {
  const fs::path d = fs::path(RIGMAP_TEST_OUTPUT) / "obj_reader" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

std::vector<fs::path> files_in(const std::string& dir) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path());
  return out;
}

rig::Rig load_uncached(const std::string& dir) {
  unsetenv("RIGMAP_CACHE_DIR");
  return rig::import_obj_folder(dir);
}

rig::Rig load_cached(const std::string& dir, const std::string& cache) {
  rig::LoadOptions o;
  o.cache_dir = cache;
  return rig::import_obj_folder(dir, o);
}

TEST(RigCache, CachedIctRigIsTheUncachedOneBitForBit) {
  if (!fs::is_directory(kIct)) GTEST_SKIP() << "needs " << kIct;
  const std::string cache = fresh_dir("cache_ict");
  const rig::Rig plain = load_uncached(kIct);
  EXPECT_TRUE(files_in(cache).empty());
  const rig::Rig first = load_cached(kIct, cache);  // builds and writes the cache
  ASSERT_EQ(files_in(cache).size(), 1u);
  const rig::Rig second = load_cached(kIct, cache);  // reads it
  for (const rig::Rig* r : {&first, &second}) {
    EXPECT_EQ(r->name, plain.name);
    expect_identical(r->neutral_mesh, plain.neutral_mesh, "cached neutral");
    expect_same_shapes(*r, plain);
  }
  // The environment variable names the folder as well.
  setenv("RIGMAP_CACHE_DIR", cache.c_str(), 1);
  const rig::Rig third = rig::import_obj_folder(kIct);
  unsetenv("RIGMAP_CACHE_DIR");
  expect_same_shapes(third, plain);
  EXPECT_EQ(files_in(cache).size(), 1u);
}

TEST(RigCache, ChangedContentsAreANewKeyWhateverTheTimes) {
  const std::string dir = fresh_dir("cache_src");
  for (const char* f : {"neutral.obj", "up.obj", "wide.obj", "quad.mtl"})
    fs::copy_file(kData + "/objset/" + f, dir + "/" + f);
  const std::string cache = fresh_dir("cache_small");
  const rig::Rig before = load_cached(dir, cache);
  EXPECT_EQ(before.shapes[0].deltas[0], Eigen::Vector3f(0, 0, 0.5f));
  // Same size, same modification time, one digit changed: up.obj moves vertex 3 to z = 0.75.
  const std::string up = dir + "/up.obj";
  const auto when = fs::last_write_time(up);
  std::ifstream in(up);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t at = text.find("1 1 0.5");
  ASSERT_NE(at, std::string::npos) << text;
  text.replace(at, 7, "1 1 0.7");
  std::ofstream(up, std::ios::binary) << text;
  fs::last_write_time(up, when);
  const rig::Rig after = load_cached(dir, cache);
  EXPECT_EQ(after.shapes[0].deltas[0], Eigen::Vector3f(0, 0, 0.7f));
  expect_same_shapes(after, load_uncached(dir));
  EXPECT_EQ(files_in(cache).size(), 2u);
  // A changed material file is a new key too (its colours are in the cached rig).
  std::ofstream(dir + "/quad.mtl", std::ios::app) << "# edited\n";
  (void)load_cached(dir, cache);
  EXPECT_EQ(files_in(cache).size(), 3u);
}

TEST(RigCache, DamagedCacheFilesAreRebuilt) {
  const std::string dir = kData + "/objset";
  const std::string cache = fresh_dir("cache_damaged");
  const rig::Rig plain = load_uncached(dir);
  (void)load_cached(dir, cache);
  const std::vector<fs::path> f = files_in(cache);
  ASSERT_EQ(f.size(), 1u);
  std::ifstream in(f[0], std::ios::binary);
  const std::string whole((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const size_t keep : {size_t{0}, size_t{5}, whole.size() / 2, whole.size() - 1}) {
    std::ofstream(f[0], std::ios::binary | std::ios::trunc) << whole.substr(0, keep);
    const rig::Rig r = load_cached(dir, cache);
    expect_identical(r.neutral_mesh, plain.neutral_mesh, "after damage");
    expect_same_shapes(r, plain);
    EXPECT_EQ(fs::file_size(f[0]), whole.size()) << "rewritten after keeping " << keep;
  }
  // A corner index past the vertices (bytes flipped inside the corner list) is refused, not used.
  std::string bad = whole;
  for (size_t k = 0; k < 4; ++k) bad[8 + 4 + 8 + 6 * 12 + 8 + 2 * 4 + 8 + k] = '\xff';
  std::ofstream(f[0], std::ios::binary | std::ios::trunc) << bad;
  expect_same_shapes(load_cached(dir, cache), plain);
}

// A digest of everything the tests compare, to hand from a child process to the parent.
uint64_t digest(const rig::Rig& r) {
  uint64_t h = 1469598103934665603ull;
  auto mix = [&](const void* p, size_t n) {
    for (size_t i = 0; i < n; ++i)
      h = (h ^ static_cast<const unsigned char*>(p)[i]) * 1099511628211ull;
  };
  const rig::TriMesh& m = r.neutral_mesh.trimesh;
  mix(m.points(), m.n_vertices() * sizeof(rig::TriMesh::Point));
  mix(m.vertex_normals(), m.n_vertices() * sizeof(rig::TriMesh::Normal));
  for (auto f : m.faces())
    for (auto v : m.fv_range(f)) {
      const int i = v.idx();
      mix(&i, sizeof i);
    }
  mix(r.neutral_mesh.face_material.data(), r.neutral_mesh.face_material.size() * 2);
  for (const rig::Blendshape& s : r.shapes) {
    mix(s.name.data(), s.name.size());
    mix(s.vertices.data(), s.vertices.size() * 4);
    mix(s.deltas.data(), s.deltas.size() * sizeof(Eigen::Vector3f));
  }
  return h;
}

TEST(RigCache, EightProcessesStartingAtOnceAgree) {
  const std::string dir = fs::is_directory(kIct) ? kIct : kData + "/objset";
  const std::string cache = fresh_dir("cache_eight");
  const std::string results = fresh_dir("cache_eight_results");
  const uint64_t expected = digest(load_uncached(dir));
  std::vector<pid_t> children;
  for (int k = 0; k < 8; ++k) {
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      int rc = 3;
      try {
        const uint64_t d = digest(load_cached(dir, cache));
        std::ofstream(results + "/" + std::to_string(k)) << d << "\n";
        rc = 0;
      } catch (...) {
      }
      _exit(rc);
    }
    children.push_back(pid);
  }
  for (const pid_t pid : children) {
    int status = 0;
    ASSERT_EQ(waitpid(pid, &status, 0), pid);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  }
  for (int k = 0; k < 8; ++k) {
    std::ifstream in(results + "/" + std::to_string(k));
    uint64_t d = 0;
    in >> d;
    EXPECT_EQ(d, expected) << "process " << k;
  }
  const std::vector<fs::path> f = files_in(cache);  // one complete file, no temporaries
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(digest(load_cached(dir, cache)), expected);
}

}  // namespace
