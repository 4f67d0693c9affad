#pragma once
// Rig importers and the rig description file (*.rig.json; the format is documented in
// docs/rigs.md, section "The rig description").

#include <string>
#include <utility>
#include <vector>

#include "rig/mesh.h"
#include "rig/rig.h"

namespace rig {

// Reads a rig description. Paths in it: "data:REL" is REL under options.data_root, "builtin:NAME"
// a built-in face, others are relative to the JSON file's folder. Throws InputError naming the
// file and the JSON key (e.g. "controls[2].drives[0].shape") for anything wrong: unknown keys,
// wrong types, unknown shapes or drivers, cycles among combination shapes, topology mismatches.
Rig read_rig_json(const std::string& path, const LoadOptions& options = {});

// The mesh files a rig description names (its neutral, identity meshes and shape meshes) as
// (JSON key, path resolved as read_rig_json resolves it), without reading any mesh. Throws
// InputError when the description is not JSON or a "data:" path has no data root.
std::vector<std::pair<std::string, std::string>> rig_json_mesh_paths(
    const std::string& path, const LoadOptions& options = {});

// A folder of OBJs in the ICT-FaceKit layout: one neutral (the file whose name contains
// "neutral"), one OBJ per blendshape named after the shape; identityNNN.obj files are identity
// components, not shapes, and are skipped. Every shape must have the neutral's vertex count and
// faces (InputError naming the file and the first mismatch). No controls: the shapes are driven by
// name.
Rig import_obj_folder(const std::string& dir, const LoadOptions& options = {});

// Writes the rig description of an OBJ folder (neutral + one shape per OBJ, paths relative to
// out_path's folder) after checking the folder imports. Temporary name + rename.
void write_obj_folder_rig_json(const std::string& dir, const std::string& out_path,
                               const LoadOptions& options = {});

// glTF 2.0 (.gltf / .glb) morph targets: the meshes that have morph targets (all meshes when none
// has), their primitives (triangles) merged, world transforms applied (not for skinned meshes),
// target names from mesh.extras.targetNames, default weights from mesh.weights, base colours
// from the materials. Compressed data (KHR_draco_mesh_compression, EXT_meshopt_compression) is
// an InputError naming the extension. Accessors and buffer views are bounds-checked.
Rig import_gltf(const std::string& path, const LoadOptions& options = {});

// The sparse difference target - neutral (|delta|_inf > tolerance), after checking that target
// has the neutral's vertices and faces (InputError naming target_file and the first mismatch).
Blendshape blendshape_from_meshes(const std::string& name, const Mesh& neutral, const Mesh& target,
                                  const std::string& target_file, double tolerance);

}  // namespace rig
