// Limits of the rig readers: hostile sizes (a glTF accessor or an OFF/PLY header declaring more
// than 50 million vertices, accessor ranges that overflow), OBJ face indices out of range, and the
// regression inputs the fuzzers found (tests/data/regress/). Each is refused with an InputError
// that says what was found, quickly and without allocating by the declared size.

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "rig/error.h"
#include "rig/mesh_io.h"
#include "rig/rig_io.h"

namespace fs = std::filesystem;

namespace {

std::string out_path(const std::string& name) {
  const std::string d = std::string(RIGMAP_TEST_OUTPUT) + "/rig_limits";
  fs::create_directories(d);
  return d + "/" + name;
}

std::string write_text(const std::string& name, const std::string& text) {
  const std::string p = out_path(name);
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

// The message of the rig::InputError that f throws ("" when it throws none).
template <typename F>
std::string input_error(F&& f) {
  try {
    f();
  } catch (const rig::InputError& e) {
    return e.what();
  }
  return "";
}

// A one-triangle glTF (data: URI buffer) whose POSITION accessor is replaced by `position`.
std::string gltf_with_position(const nlohmann::json& position) {
  // 3 vertices (36 bytes of zeros and ones) + 3 unsigned short indices.
  const std::string b64 = "AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAAAAABAAIAAAA=";
  nlohmann::json g = {
      {"asset", {{"version", "2.0"}}},
      {"scenes", {{{"nodes", {0}}}}},
      {"nodes", {{{"mesh", 0}}}},
      {"meshes", {{{"primitives", {{{"attributes", {{"POSITION", 0}}}}}}}}},
      {"buffers", {{{"byteLength", 44}, {"uri", "data:application/octet-stream;base64," + b64}}}},
      {"bufferViews", {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 36}}}},
      {"accessors", {position}}};
  return g.dump();
}

}  // namespace

TEST(RigLimits, SmallGltfIsRead) {
  // The control case: the same file with an honest accessor imports.
  const std::string p = write_text("ok.gltf", gltf_with_position({{"bufferView", 0},
                                                                  {"componentType", 5126},
                                                                  {"count", 3},
                                                                  {"type", "VEC3"},
                                                                  {"min", {0, 0, 0}},
                                                                  {"max", {1, 1, 0}}}));
  const rig::Rig r = rig::import_gltf(p);
  EXPECT_EQ(r.neutral().trimesh.n_vertices(), 3u);
}

TEST(RigLimits, GltfDeclaringMoreThan50MillionVerticesIsRefused) {
  // No bufferView: glTF says the elements are zeros, so only the count is needed to ask for
  // 60 million vertices (720 MB) from a file of a few hundred bytes.
  const auto t0 = std::chrono::steady_clock::now();
  const std::string p = write_text("huge.gltf", gltf_with_position({{"componentType", 5126},
                                                                    {"count", 60000000},
                                                                    {"type", "VEC3"},
                                                                    {"min", {0, 0, 0}},
                                                                    {"max", {0, 0, 0}}}));
  const std::string e = input_error([&] { rig::import_gltf(p); });
  EXPECT_NE(e.find("50,000,000"), std::string::npos) << e;
  EXPECT_NE(e.find("60000000"), std::string::npos) << "names the count found: " << e;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 10.0);
}

TEST(RigLimits, GltfAccessorRangesThatOverflowAreRefused) {
  // count * stride wraps around 2^64: a check written as offset + stride * (count - 1) passes.
  for (const nlohmann::json& acc :
       {nlohmann::json{{"bufferView", 0},
                       {"componentType", 5126},
                       {"count", 1537228672809129302ull},
                       {"type", "VEC3"}},
        nlohmann::json{{"bufferView", 0},
                       {"byteOffset", 18446744073709551600ull},
                       {"componentType", 5126},
                       {"count", 3},
                       {"type", "VEC3"}},
        nlohmann::json{
            {"bufferView", 7}, {"componentType", 5126}, {"count", 3}, {"type", "VEC3"}}}) {
    const std::string p = write_text("overflow.gltf", gltf_with_position(acc));
    const std::string e = input_error([&] { rig::import_gltf(p); });
    EXPECT_NE(e, "") << acc.dump();
  }
}

TEST(RigLimits, OffAndPlyDeclaringMoreThan50MillionVerticesAreRefused) {
  const std::string off =
      write_text("huge.off", "OFF\n60000000 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  std::string e = input_error([&] { rig::read_mesh(off); });
  EXPECT_NE(e.find("60000000"), std::string::npos) << e;
  const std::string ply = write_text(
      "huge.ply",
      "ply\nformat ascii 1.0\nelement vertex 60000001\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n");
  e = input_error([&] { rig::read_mesh(ply); });
  EXPECT_NE(e.find("50,000,000"), std::string::npos) << e;
}

TEST(RigLimits, ObjFaceIndicesAreCheckedBeforeUse) {
  const std::string head = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\n";
  struct Case {
    const char* face;
    const char* expect;
  } cases[] = {{"f 1 2 4\n", "vertex index 4 is out of range"},
               {"f 1 2 0\n", "vertex index 0"},
               {"f 1 2 -4\n", "vertex index -4"},
               {"f 1/1 2/2 3/1\n", "texture coordinate index 2"},
               {"f 1//1 2//1 3//9\n", "normal index 9"},
               {"f 1 2 x\n", "not an integer"}};
  for (const Case& c : cases) {
    const std::string p = write_text("bad_index.obj", head + c.face);
    const std::string e = input_error([&] { rig::read_mesh(p); });
    EXPECT_NE(e.find(c.expect), std::string::npos) << c.face << " -> " << e;
    EXPECT_NE(e.find("line 6"), std::string::npos) << e;
  }
  // Negative (relative) indices within range are fine.
  const std::string ok = write_text("neg.obj", head + "f -3 -2 -1\n");
  EXPECT_EQ(rig::read_mesh(ok).trimesh.n_faces(), 1u);
}

// Inputs the fuzzers found, checked in under tests/data/regress/: each must be refused cleanly.
TEST(RigLimits, FuzzRegressionsAreRefusedCleanly) {
  const std::string dir = std::string(RIGMAP_TEST_DATA) + "/regress";
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string p = e.path().string(), name = e.path().filename().string();
    const std::string ext = e.path().extension().string();
    if (ext == ".gltf" || ext == ".glb") {
      ++n;
      EXPECT_NE(input_error([&] { rig::import_gltf(p); }), "") << name;
    } else if (ext == ".obj" || ext == ".off" || ext == ".ply") {
      ++n;
      EXPECT_NE(input_error([&] { rig::read_mesh(p); }), "") << name;
    } else if (name.size() > 9 && name.compare(name.size() - 9, 9, ".rig.json") == 0) {
      ++n;
      EXPECT_NE(input_error([&] { rig::read_rig_json(p); }), "") << name;
    }
  }
  std::printf("%d rig regression inputs\n", n);
}
