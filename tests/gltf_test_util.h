#pragma once
// glTF export tests: a small rig with controls, a combination shape and a joint; a track that
// moves every control; reading a clip back with rigmap's importer (and the clip's skin); and the
// Khronos glTF-Validator run on a file.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_test_util.h"
#include "rig/evaluator.h"
#include "rig/gltf_export.h"
#include "rig/rig.h"
#include "rig/rig_io.h"
#include "sequence/sequence.h"

namespace gltf_test {

// A 6 x 6 grid of vertices in the z = 0 plane: shape "raise" lifts every vertex, "pinch"
// pulls one vertex, "raise_pinch" is their combination; control "lift" drives raise through a
// bent curve, "squeeze" drives pinch; joint "flap" turns the top two rows about x by "lift".
inline rig::Rig small_rig() {
  rig::Rig r;
  r.name = "small";
  r.source = "small rig";
  rig::TriMesh& tm = r.neutral_mesh.trimesh;
  const int n = 6;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) tm.add_vertex(rig::TriMesh::Point(float(x), float(y), 0.0f));
  for (int y = 0; y + 1 < n; ++y)
    for (int x = 0; x + 1 < n; ++x) {
      auto v = [&](int i, int j) { return OpenMesh::VertexHandle(j * n + i); };
      tm.add_face(v(x, y), v(x + 1, y), v(x + 1, y + 1));
      tm.add_face(v(x, y), v(x + 1, y + 1), v(x, y + 1));
      r.neutral_mesh.face_material.push_back(x < 3 ? 0 : 1);
      r.neutral_mesh.face_material.push_back(x < 3 ? 0 : 1);
    }
  r.neutral_mesh.materials = {rig::Material{"skin", {0.8f, 0.6f, 0.5f}, 0.25f, 32.0f},
                              rig::Material{"lip", {0.7f, 0.2f, 0.2f}, 0.45f, 32.0f}};
  rig::Blendshape raise{"raise", {}, {}, {}, 0.0, 1.0, 0.0};
  for (int v = 0; v < n * n; ++v) {
    raise.vertices.push_back(static_cast<uint32_t>(v));
    raise.deltas.emplace_back(0.0f, 0.1f * float(v % n), 0.5f);
  }
  rig::Blendshape pinch{"pinch", {14}, {Eigen::Vector3f(0.3f, -0.2f, 0.1f)}, {}, 0.0, 1.0, 0.0};
  rig::Blendshape both{"raise_pinch",
                       {14, 15},
                       {Eigen::Vector3f(0.0f, 0.0f, -0.4f), Eigen::Vector3f(0.1f, 0.0f, 0.2f)},
                       {"raise", "pinch"},
                       0.0,
                       1.0,
                       0.0};
  r.shapes = {raise, pinch, both};
  rig::Control lift{"lift", "mouth", 0.0,
                    1.0,    0.0,     {{"raise", rig::Curve{{0, 0.4, 1}, {0, 0.7, 1}}}}};
  rig::Control squeeze{"squeeze", "mouth", -1.0,
                       1.0,       0.0,     {{"pinch", rig::Curve::linear(0.0, 0.0, 1.0, 1.0)}}};
  r.controls = {lift, squeeze};
  rig::Joint flap;
  flap.name = "flap";
  flap.pivot = Eigen::Vector3d(0.0, 4.0, 0.0);
  flap.rotations.push_back(
      rig::JointRotation{Eigen::Vector3d::UnitX(), "lift", rig::Curve::linear(0, 0, 1, 40)});
  flap.rotations.push_back(
      rig::JointRotation{Eigen::Vector3d::UnitZ(), "squeeze", rig::Curve::linear(-1, -15, 1, 15)});
  for (int v = 4 * n; v < n * n; ++v) {
    flap.vertices.push_back(static_cast<uint32_t>(v));
    flap.weights.push_back(v < 5 * n ? 0.5f : 1.0f);
  }
  r.joints = {flap};
  r.index();
  return r;
}

// `frames` frames at 30 fps moving each parameter of `r` over (and past) its range.
inline retarget::Sequence moving_track(const rig::Rig& r, int frames) {
  retarget::Sequence track;
  track.channels = r.parameter_names();
  const Eigen::Index np = static_cast<Eigen::Index>(track.channels.size());
  track.values.resize(frames, np);
  for (int f = 0; f < frames; ++f) {
    track.frames.push_back(f);
    for (Eigen::Index p = 0; p < np; ++p) {
      const double lo = r.parameter_min()[static_cast<size_t>(p)];
      const double hi = r.parameter_max()[static_cast<size_t>(p)];
      const double s = 0.5 + 0.6 * std::sin(0.23 * f + 1.7 * double(p));  // a little beyond
      track.values(f, p) = lo + s * (hi - lo);
    }
  }
  track.valid.assign(static_cast<size_t>(frames), 1);
  track.fps = 30.0;
  return track;
}

// The clip at `path` read back: rigmap's importer for the mesh and targets, evaluated with the
// animation's weights at `key`, then the clip's skin. Positions in the importer's vertex order.
struct ReadBack {
  rig::Rig rig;
  rig::GltfClip clip;
  explicit ReadBack(const std::string& path)
      : rig(rig::import_gltf(path)), clip(rig::read_gltf_clip(path)) {}
  std::vector<Eigen::Vector3d> positions(size_t key) const {
    rig::Evaluator evaluator(rig);
    const rig::Mesh& m =
        evaluator.evaluate(clip.weights.row(static_cast<Eigen::Index>(key)).transpose());
    std::vector<Eigen::Vector3d> out;
    for (auto v : m.trimesh.vertices()) {
      const auto& p = m.trimesh.point(v);
      out.emplace_back(p[0], p[1], p[2]);
    }
    clip.skin(key, out);
    return out;
  }
};

// The largest coordinate difference between `a` and mesh `m`'s vertices (infinity when the
// counts differ).
inline double max_difference(const std::vector<Eigen::Vector3d>& a, const rig::Mesh& m) {
  if (a.size() != m.trimesh.n_vertices()) return INFINITY;
  double worst = 0.0;
  for (auto v : m.trimesh.vertices()) {
    const auto& q = m.trimesh.point(v);
    const Eigen::Vector3d p(q[0], q[1], q[2]);
    worst = std::max(worst, (p - a[static_cast<size_t>(v.idx())]).cwiseAbs().maxCoeff());
  }
  return worst;
}

// The validator's report of `path` into `report` (left null after a failure or a skip: check
// HasFailure / IsSkipped). Skips when the validator is not installed, unless the build requires it.
inline void validate(const std::string& path, nlohmann::json& report) {
  const std::string dir = RIGMAP_GLTF_VALIDATOR_DIR;
  const bool present = std::filesystem::exists(dir + "/node_modules/gltf-validator/package.json") &&
                       std::filesystem::exists(RIGMAP_NODE);
  if (!present) {
    if (RIGMAP_REQUIRE_GLTF_VALIDATOR) {
      ADD_FAILURE() << "the glTF-Validator is not in " << dir << " (or " << RIGMAP_NODE
                    << " is missing): make test installs it";
    } else {
      GTEST_SKIP_("the glTF-Validator is not installed (make test installs it)");
    }
    return;
  }
  const cli_test::RunResult run =
      cli_test::shell(std::string("'") + RIGMAP_NODE + "' '" + RIGMAP_TESTS_DIR +
                      "/gltf/validate.js' '" + dir + "' '" + path + "'");
  if (run.status != 0) {
    ADD_FAILURE() << "the validator failed on " << path << ":\n" << run.output;
    return;
  }
  report = nlohmann::json::parse(run.output);
}

// Every message of the report, one a line (for failure messages).
inline std::string messages(const nlohmann::json& report) {
  std::string out;
  for (const auto& m : report["issues"]["messages"]) out += m.dump() + "\n";
  return out;
}

}  // namespace gltf_test
