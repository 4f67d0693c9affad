// Mesh reading/writing, the rig description (JSON) and the OBJ-folder importer, with their errors.
#include "rig/rig_io.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "rig/error.h"
#include "rig/evaluator.h"
#include "rig/mesh_io.h"

namespace fs = std::filesystem;

namespace {

const std::string kData = std::string(RIGMAP_TEST_DATA) + "/rig";

std::string out_dir() {
  const fs::path d = fs::path(RIGMAP_TEST_OUTPUT) / "rig";
  fs::create_directories(d);
  return d.string();
}

std::string write_text(const std::string& name, const std::string& text) {
  const std::string p = out_dir() + "/" + name;
  std::ofstream(p) << text;
  return p;
}

// The error message of loading a rig JSON with this text.
rig::InputError json_error(const std::string& text) {
  const std::string p = write_text("bad.rig.json", text);
  try {
    rig::read_rig_json(p);
  } catch (const rig::InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for " << text;
  return rig::InputError("none");
}

std::string neutral_path() { return kData + "/objset/neutral.obj"; }

TEST(RigMeshIo, ObjQuadsTriangulatedWithMaterialsKept) {
  const rig::Mesh m = rig::read_mesh(neutral_path());
  EXPECT_EQ(m.trimesh.n_vertices(), 6u);
  ASSERT_EQ(m.trimesh.n_faces(), 4u);
  ASSERT_EQ(m.materials.size(), 2u);
  EXPECT_EQ(m.materials[0].name, "left");
  EXPECT_EQ(m.materials[1].name, "right");
  EXPECT_EQ(m.face_material, (std::vector<uint16_t>{0, 0, 1, 1}));
  EXPECT_FLOAT_EQ(m.materials[0].color[0], 0.9f);  // from quad.mtl
  EXPECT_FLOAT_EQ(m.materials[1].color[2], 0.9f);
  for (auto v : m.trimesh.vertices()) EXPECT_FLOAT_EQ(m.trimesh.normal(v)[2], 1.0f);
}

TEST(RigMeshIo, WriteObjRoundTripsAndLeavesNoTemporary) {
  const rig::Mesh m = rig::read_mesh(neutral_path());
  const std::string p = out_dir() + "/roundtrip.obj";
  fs::remove(p);
  rig::write_obj(m, p);
  const rig::Mesh back = rig::read_mesh(p);
  ASSERT_EQ(back.trimesh.n_vertices(), m.trimesh.n_vertices());
  for (auto v : m.trimesh.vertices()) EXPECT_EQ(back.trimesh.point(v), m.trimesh.point(v));
  EXPECT_EQ(back.face_material, m.face_material);
  EXPECT_EQ(back.materials[1].name, "right");
  for (const auto& e : fs::directory_iterator(out_dir()))
    EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << e.path();
}

TEST(RigMeshIo, WriteObjRefusesNonFinite) {
  rig::Mesh m = rig::read_mesh(neutral_path());
  m.trimesh.point(OpenMesh::VertexHandle(2))[1] = std::nanf("");
  const std::string p = out_dir() + "/nan.obj";
  fs::remove(p);
  EXPECT_THROW(rig::write_obj(m, p), rig::InputError);
  EXPECT_FALSE(fs::exists(p));
}

TEST(RigMeshIo, MissingFileAndUnknownFormat) {
  EXPECT_THROW(rig::read_mesh(kData + "/nope.obj"), rig::InputError);
  const std::string p = write_text("mesh.xyz", "1 2 3\n");
  EXPECT_THROW(rig::read_mesh(p), rig::InputError);
}

TEST(RigObjFolder, ImportsShapesAsSparseDeltas) {
  const rig::Rig r = rig::import_obj_folder(kData + "/objset");
  ASSERT_EQ(r.parameter_names(), (std::vector<std::string>{"up", "wide"}));
  ASSERT_EQ(r.shapes[0].vertices, (std::vector<uint32_t>{2}));
  EXPECT_EQ(r.shapes[0].deltas[0], Eigen::Vector3f(0, 0, 0.5f));
  ASSERT_EQ(r.shapes[1].vertices, (std::vector<uint32_t>{4, 5}));
  rig::Evaluator ev(r);
  Eigen::VectorXd w(2);
  w << 1.0, 0.5;
  const rig::Mesh& m = ev.evaluate(w);
  const auto& p4 = m.trimesh.point(OpenMesh::VertexHandle(4));
  const auto& p5 = m.trimesh.point(OpenMesh::VertexHandle(5));
  EXPECT_FLOAT_EQ(p4[0], 2.25f);
  EXPECT_FLOAT_EQ(p5[1], 1.125f);
  EXPECT_EQ(m.face_material, (std::vector<uint16_t>{0, 0, 1, 1}));
}

TEST(RigObjFolder, VertexCountMismatchNamesTheFile) {
  const rig::Mesh n = rig::read_mesh(neutral_path());
  const std::string bad = kData + "/bad/bad_count.obj";
  const rig::Mesh b = rig::read_mesh(bad);
  try {
    rig::blendshape_from_meshes("bad", n, b, bad, 1e-6);
    FAIL();
  } catch (const rig::InputError& e) {
    EXPECT_EQ(e.file(), bad);
    EXPECT_NE(std::string(e.what()).find("5 vertices, the neutral has 6"), std::string::npos)
        << e.what();
  }
}

TEST(RigObjFolder, FaceMismatchNamesTheFirstTriangle) {
  const rig::Mesh n = rig::read_mesh(neutral_path());
  const std::string bad = kData + "/bad/bad_face.obj";
  const rig::Mesh b = rig::read_mesh(bad);
  try {
    rig::blendshape_from_meshes("bad", n, b, bad, 1e-6);
    FAIL();
  } catch (const rig::InputError& e) {
    EXPECT_EQ(e.file(), bad);
    EXPECT_EQ(e.where(), "triangle 3");
    EXPECT_NE(std::string(e.what()).find("uses vertex 4 where the neutral uses vertex 3"),
              std::string::npos)
        << e.what();
  }
}

TEST(RigObjFolder, FromObjWritesALoadableDescription) {
  const std::string p = out_dir() + "/objset.rig.json";
  fs::remove(p);
  rig::write_obj_folder_rig_json(kData + "/objset", p);
  const rig::Rig r = rig::read_rig_json(p);
  EXPECT_EQ(r.parameter_names(), (std::vector<std::string>{"up", "wide"}));
  EXPECT_EQ(r.shapes[1].vertices.size(), 2u);
}

// A rig description over the quad folder with controls, a combination and a joint.
std::string quad_json(const std::string& extra_controls = "") {
  const std::string d = kData + "/objset/";
  return R"({
  "format": "rigmap-rig", "version": 1, "name": "quad",
  "neutral": ")" +
         d + R"(neutral.obj",
  "shapes": [
    {"name": "up", "mesh": ")" +
         d + R"(up.obj"},
    {"name": "wide", "mesh": ")" +
         d + R"(wide.obj"},
    {"name": "fix", "combination": ["up", "wide"], "vertices": [0], "deltas": [[0, 0, -1]]}
  ],
  "controls": [
    {"name": "lift", "group": "g", "min": -1, "max": 1,
     "drives": [{"shape": "up", "keys": [[0, 0], [1, 1]]}, {"shape": "wide", "keys": [[-1, 1], [0, 0]]}]},
    {"name": "spread", "drives": [{"shape": "wide"}]},
    {"name": "turn", "min": 0, "max": 1})" +
         extra_controls + R"(
  ],
  "joints": [
    {"name": "hinge", "pivot": [0, 0, 0], "materials": ["right"],
     "rotations": [{"axis": [0, 0, 1], "driver": "turn", "keys": [[0, 0], [1, 180]]}]}
  ],
  "materials": {"left": {"color": [0.5, 0.25, 0.125]}}
})";
}

TEST(RigJson, FullDescriptionEvaluates) {
  const rig::Rig r = rig::read_rig_json(write_text("quad.rig.json", quad_json()));
  ASSERT_EQ(r.parameter_names(), (std::vector<std::string>{"lift", "spread", "turn"}));
  EXPECT_EQ(r.controls[0].group, "g");
  EXPECT_FLOAT_EQ(r.neutral().materials[0].color[1], 0.25f);
  ASSERT_EQ(r.joints.size(), 1u);
  EXPECT_EQ(r.joints[0].vertices.size(), 4u);  // the vertices of the "right" faces: 2, 5, 6, 3
  rig::Evaluator ev(r);
  Eigen::VectorXd p(3);
  p << 1.0, 1.0, 0.0;  // up = 1, wide = 1 -> fix = 1
  const rig::Mesh& m = ev.evaluate(p);
  EXPECT_FLOAT_EQ(m.trimesh.point(OpenMesh::VertexHandle(0))[2], -1.0f);
  EXPECT_FLOAT_EQ(m.trimesh.point(OpenMesh::VertexHandle(2))[2], 0.5f);
  EXPECT_FLOAT_EQ(m.trimesh.point(OpenMesh::VertexHandle(4))[0], 2.5f);
  p << -1.0, 0.0, 1.0;  // wide = 1 from below zero; half a turn about z through the origin
  const rig::Mesh& t = ev.evaluate(p);
  const auto& q = t.trimesh.point(OpenMesh::VertexHandle(4));  // (2.5, 0, 0) -> (-2.5, 0, 0)
  EXPECT_NEAR(q[0], -2.5f, 1e-5);
  EXPECT_NEAR(q[1], 0.0f, 1e-5);
  EXPECT_FLOAT_EQ(t.trimesh.point(OpenMesh::VertexHandle(0))[0], 0.0f);  // not in the joint
}

TEST(RigJson, UnknownShapeNamesTheKey) {
  std::string t = quad_json();
  t.replace(t.find("\"shape\": \"up\""), 13, "\"shape\": \"upp\"");
  const rig::InputError e = json_error(t);
  EXPECT_EQ(e.where(), "controls[0].drives[0].shape");
  EXPECT_NE(std::string(e.what()).find("unknown shape 'upp'"), std::string::npos) << e.what();
}

TEST(RigJson, CycleInCombinationsNamesTheKey) {
  std::string t = quad_json();
  const std::string from = "\"combination\": [\"up\", \"wide\"]";
  t.replace(t.find(from), from.size(), "\"combination\": [\"up\", \"fix\"]");
  const rig::InputError e = json_error(t);
  EXPECT_NE(e.where().find("shapes[2].combination"), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("cycle"), std::string::npos) << e.what();
}

TEST(RigJson, TopologyMismatchNamesTheFile) {
  std::string t = quad_json();
  const std::string wide = kData + "/objset/wide.obj";
  t.replace(t.find(wide), wide.size(), kData + "/bad/bad_face.obj");
  const rig::InputError e = json_error(t);
  EXPECT_NE(std::string(e.what()).find("bad_face.obj"), std::string::npos) << e.what();
  EXPECT_EQ(e.where(), "triangle 3");
}

TEST(RigJson, UnknownKeyWrongTypeAndMissingFileNameTheKey) {
  std::string t = quad_json();
  t.replace(t.find("\"group\": \"g\""), 12, "\"gruop\": \"g\"");
  EXPECT_EQ(json_error(t).where(), "controls[0].gruop");
  t = quad_json();
  t.replace(t.find("\"min\": -1"), 9, "\"min\": \"low\"");
  EXPECT_EQ(json_error(t).where(), "controls[0].min");
  t = quad_json();
  t.replace(t.find("up.obj"), 6, "nothing.obj");
  EXPECT_EQ(json_error(t).where(), "shapes[0].mesh");
  t = quad_json(R"(, {"name": "lift"})");
  EXPECT_EQ(json_error(t).where(), "controls[3].name");  // duplicate
  t = quad_json();
  t.replace(t.find("\"driver\": \"turn\""), 16, "\"driver\": \"twist\"");
  EXPECT_EQ(json_error(t).where(), "joints[0].rotations[0].driver");
  t = quad_json();
  t.replace(t.find("[[0, 0], [1, 180]]"), 18, "[[1, 0], [0, 180]]");
  EXPECT_EQ(json_error(t).where(), "joints[0].rotations[0].keys[1]");
  EXPECT_EQ(json_error("{ \"neutral\": 3 ").where().rfind("byte ", 0), 0u);
}

TEST(RigJson, DataPathsNeedADataRoot) {
  const std::string t =
      R"({"neutral": "data:objset/neutral.obj", "shapes": [{"name": "up", "mesh": "data:objset/up.obj"}]})";
  const std::string p = write_text("data.rig.json", t);
  try {
    rig::read_rig_json(p);
    FAIL();
  } catch (const rig::InputError& e) {
    EXPECT_EQ(e.where(), "neutral");
  }
  rig::LoadOptions o;
  o.data_root = kData;
  const rig::Rig r = rig::read_rig_json(p, o);
  EXPECT_EQ(r.parameter_names(), (std::vector<std::string>{"up"}));
}

TEST(RigJson, LoadRigDispatchesBySpec) {
  EXPECT_EQ(rig::load_rig(kData + "/objset").shapes.size(), 2u);
  EXPECT_EQ(rig::load_rig(write_text("q2.rig.json", quad_json())).controls.size(), 3u);
  EXPECT_THROW(rig::load_rig(kData + "/missing.rig.json"), rig::InputError);
  EXPECT_THROW(rig::load_rig("builtin:nobody"), rig::InputError);
}

}  // namespace
