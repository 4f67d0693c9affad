#pragma once
// Reading and writing meshes: OBJ / PLY / OFF in (through OpenMesh), OBJ out.

#include <functional>
#include <string>
#include <vector>

#include "rig/mesh.h"

namespace rig {

// Reads an OBJ, PLY or OFF file (polygons are triangulated as fans, in file order). An OBJ in the
// subset that exported rigs use (v / vt / vn / f / usemtl / g / o / s / mtllib, comments) is read
// by rigmap's own parser, which gives the same mesh as OpenMesh bit for bit (same coordinates,
// the same polygons added in the same order) several times faster; any other file, or an OBJ
// outside the subset, goes through read_mesh_with_openmesh, whose checks and messages it keeps.
// For an OBJ the per-face materials come from its `usemtl` (or, without any, `g`) lines, read
// from the text, and the colours from its `mtllib` file when it is there; other formats get one
// material "default". Vertex normals are computed. Throws InputError (unreadable file, no faces,
// a vertex count that OpenMesh changed because the mesh is not manifold). `check_read`, when set,
// is called with the mesh's path and with its material library's before either is opened (it
// throws to refuse one).
Mesh read_mesh(const std::string& path,
               const std::function<void(const std::string&)>& check_read = {});

// The same through OpenMesh's reader for every format (rigmap's OBJ checks first): the reference
// that read_mesh's own OBJ parser is compared with in the tests and the benchmark.
Mesh read_mesh_with_openmesh(const std::string& path,
                             const std::function<void(const std::string&)>& check_read = {});

// Writes `mesh` as OBJ (v, vn, one `usemtl` per run of faces with one material, f v//vn) under a
// temporary name in the same folder, renamed when complete. Throws InputError for a non-finite
// coordinate (nothing is written) and std::runtime_error when the write fails.
void write_obj(const Mesh& mesh, const std::string& path);

// Recomputes area-weighted vertex normals (and face normals) of mesh.trimesh.
void compute_normals(TriMesh& mesh);

}  // namespace rig
