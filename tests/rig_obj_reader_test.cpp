// rigmap's own OBJ parser against OpenMesh's reader: the same meshes bit for bit (coordinates,
// triangles and their half-edge structure, normals, materials) on the test meshes, on hand-made
// files that use every part of the subset, on files outside it (read through OpenMesh), and on
// the ICT-FaceKit set, whose folder import is compared with one built through OpenMesh.
#include <gtest/gtest.h>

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

}  // namespace
