// glTF out: write_gltf_clip read back by rigmap's importer gives the evaluator's vertices, the
// Khronos glTF-Validator finds nothing, sparse targets where they are smaller, refusals.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>

#include "gltf_test_util.h"
#include "rig/bind.h"
#include "rig/builtin.h"
#include "rig/error.h"

namespace fs = std::filesystem;

namespace {

std::string out_path(const std::string& name) {
  const fs::path d = fs::path(RIGMAP_TEST_OUTPUT) / "gltf_export";
  fs::create_directories(d);
  return (d / name).string();
}

// Exports `track` on `r` to `path`, reads it back and compares every `step`-th frame with the
// rig's own evaluation; returns the stats.
rig::GltfClipStats round_trip(const rig::Rig& r, const retarget::Sequence& track,
                              const std::string& path, int step) {
  const rig::GltfClipStats stats = rig::write_gltf_clip(r, track, "track", path);
  EXPECT_EQ(stats.bytes, fs::file_size(path));
  const gltf_test::ReadBack back(path);
  EXPECT_EQ(back.rig.neutral().trimesh.n_vertices(), r.neutral().trimesh.n_vertices());
  // Every face but those of parts the renderer leaves out (rig/materials.h).
  size_t drawn = 0;
  const rig::Mesh& neutral = r.neutral();
  for (size_t f = 0; f < neutral.trimesh.n_faces(); ++f)
    drawn +=
        f >= neutral.face_material.size() || neutral.materials.at(neutral.face_material[f]).visible;
  EXPECT_EQ(back.rig.neutral().trimesh.n_faces(), drawn);
  // Every shape is a target of the same name, in order.
  EXPECT_EQ(back.rig.shapes.size(), r.shapes.size());
  for (size_t s = 0; s < std::min(back.rig.shapes.size(), r.shapes.size()); ++s)
    EXPECT_EQ(back.rig.shapes[s].name, r.shapes[s].name);
  EXPECT_EQ(back.clip.times.size(), static_cast<size_t>(track.num_frames()));
  const rig::BoundTrack bound = rig::bind_track(track, r, "track");
  rig::Evaluator evaluator(r);
  for (int f = 0; f < track.num_frames(); f += step) {
    EXPECT_NEAR(back.clip.times[static_cast<size_t>(f)],
                double(track.frames[static_cast<size_t>(f)] - track.frames[0]) / track.fps, 1e-6);
    const rig::Mesh& posed = evaluator.evaluate(bound.parameters.row(f).transpose());
    // The animation's weights are the evaluator's (combinations as products).
    for (Eigen::Index s = 0; s < evaluator.shape_weights().size(); ++s)
      EXPECT_NEAR(back.clip.weights(f, s), evaluator.shape_weights()[s], 1e-6) << "frame " << f;
    EXPECT_LE(gltf_test::max_difference(back.positions(static_cast<size_t>(f)), posed), 1e-5)
        << "frame " << f;
  }
  return stats;
}

TEST(RigGltfExport, SmallRigWithCombinationAndJointReadsBack) {
  const rig::Rig r = gltf_test::small_rig();
  const retarget::Sequence track = gltf_test::moving_track(r, 40);
  const rig::GltfClipStats stats = round_trip(r, track, out_path("small.glb"), 1);
  EXPECT_EQ(stats.targets, 3u);
  EXPECT_EQ(stats.joints, 1u);
  EXPECT_EQ(stats.frames, 40u);
  // raise moves every vertex (dense is smaller), pinch and raise_pinch one or two (sparse).
  EXPECT_EQ(stats.sparse_targets, 2u);
  // The two materials are two primitives on one set of vertices; their colours come back.
  const rig::Rig back = rig::import_gltf(out_path("small.glb"));
  ASSERT_EQ(back.neutral().materials.size(), 2u);
  EXPECT_EQ(back.neutral().materials[1].name, "lip");
  EXPECT_NEAR(back.neutral().materials[1].color[1], 0.2f, 1e-6);
  EXPECT_NEAR(back.neutral().materials[1].specular, 0.45f, 1e-6);
  // The joint is a skin: the root and the flap.
  const gltf_test::ReadBack clip(out_path("small.glb"));
  ASSERT_EQ(clip.clip.skin_joints.size(), r.neutral().trimesh.n_vertices());
  EXPECT_EQ(clip.clip.joint_matrices.at(0).size(), 2u);
}

TEST(RigGltfExport, GltfJsonReadsBackAsTheGlb) {
  const rig::Rig r = gltf_test::small_rig();
  const retarget::Sequence track = gltf_test::moving_track(r, 12);
  round_trip(r, track, out_path("small.gltf"), 1);
  round_trip(r, track, out_path("small12.glb"), 1);
  const gltf_test::ReadBack a(out_path("small.gltf")), b(out_path("small12.glb"));
  EXPECT_EQ(a.clip.weights, b.clip.weights);
  EXPECT_EQ(a.positions(7), b.positions(7));
}

TEST(RigGltfExport, BuiltinCharacterReadsBack) {
  const rig::Rig r = rig::builtin_character();
  retarget::Sequence track = gltf_test::moving_track(r, 30);
  // Frame numbers with a gap: keys follow the frame numbers at the track's rate.
  track.fps = 24.0;
  for (size_t f = 0; f < track.frames.size(); ++f)
    track.frames[f] = 100 + int64_t(f) + (f > 9 ? 3 : 0);
  const rig::GltfClipStats stats = round_trip(r, track, out_path("character.glb"), 3);
  EXPECT_EQ(stats.joints, r.joints.size());
  EXPECT_GT(stats.sparse_targets, 0u);
  EXPECT_LT(stats.target_bytes, stats.dense_target_bytes);
}

TEST(RigGltfExport, ValidatorFindsNothing) {
  const rig::Rig small = gltf_test::small_rig();
  const rig::Rig character = rig::builtin_character();
  const std::vector<std::pair<std::string, const rig::Rig*>> files = {
      {"valid_small.glb", &small},
      {"valid_small.gltf", &small},
      {"valid_character.glb", &character}};
  for (const auto& [name, r] : files) {
    rig::write_gltf_clip(*r, gltf_test::moving_track(*r, 20), "track", out_path(name));
    nlohmann::json report;
    gltf_test::validate(out_path(name), report);
    if (IsSkipped() || HasFailure()) return;
    EXPECT_EQ(report["issues"]["numErrors"], 0) << name << "\n" << gltf_test::messages(report);
    EXPECT_EQ(report["issues"]["numWarnings"], 0) << name << "\n" << gltf_test::messages(report);
    EXPECT_EQ(report["issues"]["numInfos"], 0) << name << "\n" << gltf_test::messages(report);
    EXPECT_EQ(report["issues"]["numHints"], 0) << name << "\n" << gltf_test::messages(report);
    // The validator saw what was written: the animation and, for the rigs with joints, a skin.
    EXPECT_EQ(report["info"]["animationCount"], 1) << name;
    EXPECT_EQ(report["info"]["hasSkins"], true) << name;
    EXPECT_EQ(report["info"]["hasMorphTargets"], true) << name;
  }
}

TEST(RigGltfExport, IctFaceKitIsSparseValidAndReadsBack) {
  const std::string dir = std::string(RIGMAP_SHARED_DATA) + "/ict-facekit";
  if (!fs::is_directory(dir)) GTEST_SKIP() << "needs " << dir;
  const rig::Rig r = rig::load_rig(dir);
  const std::string path = out_path("ict.glb");
  const rig::GltfClipStats stats = round_trip(r, gltf_test::moving_track(r, 10), path, 3);
  EXPECT_EQ(stats.targets, r.shapes.size());
  EXPECT_EQ(stats.joints, 0u);
  // Each ICT shape moves a part of the face: every target is sparse, the targets about half of
  // the dense size (51%).
  EXPECT_EQ(stats.sparse_targets, r.shapes.size());
  EXPECT_LT(double(stats.target_bytes), 0.6 * double(stats.dense_target_bytes));
  // The materials as the renderer draws them: the eye cards left out, the eyelashes blended.
  const gltf_test::ReadBack back(path);
  std::map<std::string, float> opacity;
  for (const rig::Material& m : back.rig.neutral().materials) opacity[m.name] = m.opacity;
  EXPECT_EQ(opacity.count("M_EyeOcclusion") + opacity.count("M_LacrimalFluid") +
                opacity.count("M_EyeBlend"),
            0u);
  ASSERT_EQ(opacity.count("M_EyeLashes"), 1u);
  EXPECT_LT(opacity["M_EyeLashes"], 1.0f);
  EXPECT_EQ(opacity["M_Face"], 1.0f);
  nlohmann::json report;
  gltf_test::validate(path, report);
  if (IsSkipped() || HasFailure()) return;
  EXPECT_EQ(report["issues"]["numErrors"], 0) << gltf_test::messages(report);
  EXPECT_EQ(report["issues"]["numWarnings"], 0) << gltf_test::messages(report);
  EXPECT_EQ(report["issues"]["numInfos"].get<int>() + report["issues"]["numHints"].get<int>(), 0)
      << gltf_test::messages(report);
}

TEST(RigGltfExport, RefusesWhatGltfCannotSay) {
  rig::Rig r = gltf_test::small_rig();
  const retarget::Sequence track = gltf_test::moving_track(r, 3);
  EXPECT_THROW(rig::write_gltf_clip(r, track, "track", out_path("clip.fbx")), rig::InputError);
  // A vertex on two joints: a skin blends, the rig composes.
  rig::Rig two = r;
  two.joints.push_back(two.joints[0]);
  two.joints[1].name = "flap2";
  two.index();
  try {
    rig::write_gltf_clip(two, track, "track", out_path("two.glb"));
    ADD_FAILURE() << "expected an InputError";
  } catch (const rig::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("also follows joint 'flap'"), std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(out_path("two.glb")));
  // Key times must increase.
  Eigen::MatrixXd p = Eigen::MatrixXd::Zero(2, 2);
  EXPECT_THROW(rig::write_gltf_clip(r, p, {0.5, 0.5}, out_path("times.glb")), rig::InputError);
  // No frames, no clip.
  EXPECT_THROW(rig::write_gltf_clip(r, Eigen::MatrixXd(0, 2), {}, out_path("empty.glb")),
               rig::InputError);
}

}  // namespace
