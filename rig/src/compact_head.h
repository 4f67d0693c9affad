#pragma once
// What the compact ICT heads share (rig/compact_actor.h, rig/compact_character.h): decimating an
// ICT-FaceKit neutral to a head small enough to check in, reading ICT shapes at the vertices it
// kept, and writing a shape's sparse deltas. Internal to rigmap::rig.

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "rig/mesh.h"

namespace rig::compact_detail {

struct CompactHead {
  Mesh mesh;                  // the decimated head: ICT's drawn materials plus M_Lips
  std::vector<int> original;  // the ICT vertex of each of its vertices
};

// `ict` is an ICT-FaceKit neutral (its vertices and faces; the positions may have been moved, as
// the character's are) read from `neutral_path` (named in errors). The shading cards the
// renderer leaves out are dropped, the lips made faces of their own (M_Lips), the eyes' painted
// fronts kept whole, the lips' outline kept as a feature, and the rest decimated with OpenMesh's
// decimater (quadric error, no normal flips) to `target_vertices`.
CompactHead decimate_ict_head(const Mesh& ict, const std::string& neutral_path,
                              size_t target_vertices);

// For each of `files` (ICT shape names, `ict_dir/NAME.obj`): the shape's position minus the
// neutral's (`neutral`, ICT's own) at each vertex of `at` (ICT vertex indices). Read on up to 4
// threads, each file into its own slot; the first failing file in order is rethrown.
std::vector<std::vector<Eigen::Vector3d>> read_ict_offsets(const std::string& ict_dir,
                                                           const std::vector<std::string>& files,
                                                           const TriMesh& neutral,
                                                           const std::vector<int>& at);

// {"name", "vertices", "deltas"}: the vertices whose delta reaches 5e-4 (mesh units) in some
// axis, each delta rounded to 1e-4.
nlohmann::ordered_json sparse_shape_json(const std::string& name,
                                         const std::vector<Eigen::Vector3d>& delta);

}  // namespace rig::compact_detail
