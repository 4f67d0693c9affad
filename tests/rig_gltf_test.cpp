// glTF 2.0 morph targets: RobotExpressive.glb, and errors for what cannot be decoded.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "rig/error.h"
#include "rig/evaluator.h"
#include "rig/rig.h"
#include "rig/rig_io.h"

namespace fs = std::filesystem;

namespace {

std::string out_dir() {
  const fs::path d = fs::path(RIGMAP_TEST_OUTPUT) / "rig";
  fs::create_directories(d);
  return d.string();
}

TEST(RigGltf, RobotExpressiveMorphTargets) {
  const std::string glb = std::string(RIGMAP_SHARED_DATA) + "/robotexpressive/RobotExpressive.glb";
  if (!fs::exists(glb)) GTEST_SKIP() << "needs " << glb;
  const rig::Rig r = rig::load_rig(glb);
  // The three head meshes share the target names; each name is one shape.
  ASSERT_EQ(r.parameter_names(), (std::vector<std::string>{"Angry", "Surprised", "Sad"}));
  const rig::Mesh& n = r.neutral();
  EXPECT_GT(n.trimesh.n_vertices(), 100u);
  EXPECT_EQ(n.face_material.size(), n.trimesh.n_faces());
  EXPECT_GE(n.materials.size(), 1u);
  for (const rig::Blendshape& s : r.shapes) {
    EXPECT_GT(s.vertices.size(), 10u) << s.name;
    EXPECT_DOUBLE_EQ(s.default_weight, 0.0);
  }
  rig::Evaluator ev(r);
  Eigen::VectorXd w = Eigen::VectorXd::Zero(3);
  w[1] = 1.0;
  const rig::Mesh& m = ev.evaluate(w);
  // Surprised moves exactly its vertices by their deltas.
  const rig::Blendshape& s = r.shapes[1];
  for (size_t k = 0; k < s.vertices.size(); k += 7) {
    const OpenMesh::VertexHandle vh(static_cast<int>(s.vertices[k]));
    const auto d = m.trimesh.point(vh) - n.trimesh.point(vh);
    EXPECT_NEAR(d[0], s.deltas[k][0], 1e-6);
    EXPECT_NEAR(d[1], s.deltas[k][1], 1e-6);
    EXPECT_NEAR(d[2], s.deltas[k][2], 1e-6);
  }
  for (auto v : m.trimesh.vertices()) {
    const auto& nn = m.trimesh.normal(v);
    ASSERT_NEAR(nn.norm(), 1.0f, 1e-4);
  }
}

// A minimal glTF (one triangle, one morph target) in an embedded data URI, with a hook to break it.
std::string triangle_gltf(const std::string& extra_top, int byte_length = 72,
                          const std::string& prim_extra = "") {
  // 3 positions + 3 target deltas, 36 bytes each, base64 of little-endian floats.
  // positions (0,0,0) (1,0,0) (0,1,0); deltas (0,0,0) (0,0,0) (0,0,1)
  const std::string b64 =
      "AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAA"
      "AIA/";
  return R"({"asset": {"version": "2.0"}, )" + extra_top + R"(
  "buffers": [{"byteLength": 72, "uri": "data:application/octet-stream;base64,)" +
         b64 + R"("}],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": )" +
         std::to_string(byte_length) + R"(}],
  "accessors": [
    {"bufferView": 0, "byteOffset": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0,0,0], "max": [1,1,0]},
    {"bufferView": 0, "byteOffset": 36, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0,0,0], "max": [0,0,1]}],
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "targets": [{"POSITION": 1}])" +
         prim_extra + R"(}],
              "weights": [0.25], "extras": {"targetNames": ["lift"]}}],
  "nodes": [{"mesh": 0, "translation": [10, 0, 0]}],
  "scenes": [{"nodes": [0]}], "scene": 0})";
}

std::string write(const std::string& name, const std::string& text) {
  const std::string p = out_dir() + "/" + name;
  std::ofstream(p) << text;
  return p;
}

TEST(RigGltf, MinimalTriangleWithNodeTransformAndDefaultWeight) {
  const rig::Rig r = rig::import_gltf(write("tri.gltf", triangle_gltf("")));
  ASSERT_EQ(r.parameter_names(), (std::vector<std::string>{"lift"}));
  EXPECT_DOUBLE_EQ(r.default_parameters()[0], 0.25);
  EXPECT_EQ(r.neutral().trimesh.n_faces(), 1u);
  EXPECT_FLOAT_EQ(r.neutral().trimesh.point(OpenMesh::VertexHandle(1))[0], 11.0f);
  rig::Evaluator ev(r);
  const rig::Mesh& m = ev.evaluate(Eigen::VectorXd::Ones(1));
  EXPECT_FLOAT_EQ(m.trimesh.point(OpenMesh::VertexHandle(2))[2], 1.0f);
}

TEST(RigGltf, CompressionExtensionsAreNamed) {
  for (const std::string ext : {"KHR_draco_mesh_compression", "EXT_meshopt_compression"}) {
    const std::string top =
        R"("extensionsUsed": [")" + ext + R"("], "extensionsRequired": [")" + ext + R"("],)";
    try {
      rig::import_gltf(write("compressed.gltf", triangle_gltf(top)));
      FAIL() << ext;
    } catch (const rig::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(ext), std::string::npos) << e.what();
    }
  }
  // Draco on a primitive without being required.
  try {
    rig::import_gltf(write(
        "draco_prim.gltf",
        triangle_gltf(
            R"("extensionsUsed": ["KHR_draco_mesh_compression"],)", 72,
            R"(, "extensions": {"KHR_draco_mesh_compression": {"bufferView": 0, "attributes": {"POSITION": 0}}})")));
    FAIL();
  } catch (const rig::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("KHR_draco_mesh_compression"), std::string::npos)
        << e.what();
  }
}

TEST(RigGltf, AccessorPastItsBufferViewIsAnError) {
  try {
    rig::import_gltf(write("short.gltf", triangle_gltf("", 48)));
    FAIL();
  } catch (const rig::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("runs past its bufferView"), std::string::npos)
        << e.what();
    EXPECT_NE(e.where().find("targets[0]"), std::string::npos) << e.where();
  }
}

}  // namespace
