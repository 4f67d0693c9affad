#pragma once
// glTF 2.0 out: a rig's mesh and one animation baked from a parameter track (docs/rigs.md,
// `rigmap export`).
//
// What the file holds:
//   - the neutral mesh (POSITION, the neutral's area-weighted NORMAL, one primitive per material
//     sharing the vertices, the materials' base colours);
//   - every shape as a morph target (POSITION deltas only), combination shapes included, in
//     rig.shapes order, named in mesh.extras.targetNames; a target is a sparse accessor when
//     that is smaller than the dense one (indices + deltas of the vertices it moves against
//     12 bytes a vertex);
//   - joints (when the rig has any): a root node and one node per joint at its pivot, a skin
//     whose vertices follow their joint with the rig's weight and the root with the rest;
//   - one animation, a key per frame (LINEAR): the morph weights the evaluator gives at each
//     frame (controls baked through their driven keys, combinations as products) and each
//     joint's rotation (a quaternion).
// A viewer evaluating it (morph targets, then linear blend skinning) gets the rig's vertices, as
// long as no vertex follows two joints (the rig applies joints one after another; that is refused).

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "rig/rig.h"
#include "sequence/sequence.h"

namespace rig {

struct GltfClipStats {
  size_t bytes = 0;               // the file's size
  size_t frames = 0;              // animation keys
  size_t targets = 0;             // morph targets
  size_t sparse_targets = 0;      // of which sparse
  size_t joints = 0;              // rig joints (the skin has one more: the root)
  size_t target_bytes = 0;        // the morph targets' data as written
  size_t dense_target_bytes = 0;  // what dense accessors would have taken (12 bytes a vertex)
};

// parameters: #frames x #P in rig.parameter_names() order (clamped as the Evaluator clamps);
// times: #frames seconds, strictly increasing. `path` ending in .glb is binary glTF, .gltf is
// JSON with the buffer embedded (base64); anything else is an InputError. Written atomically.
// Throws InputError for a rig that cannot be expressed (a vertex on two joints, a skin weight
// outside [0, 1]) or times that do not increase.
GltfClipStats write_gltf_clip(const Rig& rig, const Eigen::MatrixXd& parameters,
                              const std::vector<double>& times, const std::string& path);

// A track (a parameter sequence) bound to the rig by channel name (rig::bind_track; `track_name`
// names it in errors), a key per frame at (frame - first frame) / fps seconds.
GltfClipStats write_gltf_clip(const Rig& rig, const retarget::Sequence& track,
                              const std::string& track_name, const std::string& path);

// A glTF clip read back the way a viewer plays it (for checks; rigmap's importer, import_gltf,
// reads the mesh and the morph targets): the first animation's key times, the morph weights of
// its "weights" channel (#keys x #targets; zeros without one) and the skin of the first skinned
// mesh node. Throws InputError naming the file and the key for anything it cannot follow.
struct GltfClip {
  std::vector<double> times;
  Eigen::MatrixXd weights;
  // Per vertex, four (skin joint, weight) pairs; empty without a skin.
  std::vector<std::array<int, 4>> skin_joints;
  std::vector<std::array<float, 4>> skin_weights;
  // [key][skin joint]: the joint's world matrix at that key times its inverse bind matrix.
  std::vector<std::vector<Eigen::Matrix4d>> joint_matrices;
  // Linear blend skinning of positions (#V, after the morph targets) at `key`; no-op without a
  // skin.
  void skin(size_t key, std::vector<Eigen::Vector3d>& positions) const;
};
GltfClip read_gltf_clip(const std::string& path);

}  // namespace rig
