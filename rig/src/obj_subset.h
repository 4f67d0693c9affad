#pragma once
// rigmap's own OBJ reader for the subset that exported face rigs use: `v x y z`, `vt u v [w]`,
// `vn x y z`, `f` with corners `v`, `v/vt`, `v//vn`, `v/vt/vn` (positive or negative indices,
// polygons of any size), `usemtl`, `g`, `o`, `s`, `mtllib`, comments and empty lines. It gives
// what OpenMesh's reader gives for such a file (the same float for every coordinate, the same
// polygons handed to TriMesh::add_face in the same order, so the same triangles) at a fraction of
// the cost. Anything outside the subset (another keyword, a malformed number, an index out of
// range, a face that repeats a vertex, leading white space, control characters, ...) makes the
// parse answer false and the caller reads the file with OpenMesh, whose checks and messages stay
// the reference.

#include <cstdint>
#include <string>
#include <vector>

#include "rig/mesh.h"

namespace rig::detail {

struct ObjText {
  std::vector<OpenMesh::Vec3f> positions;   // one per `v` line, in file order
  std::vector<uint32_t> corners;            // 0-based vertex indices of every polygon, in order
  std::vector<uint32_t> polygon_sizes;      // corners per polygon (>= 3)
  std::vector<uint16_t> triangle_material;  // one per triangle of the fans, as read_mesh sets them
  std::vector<std::string> material_names;  // by first use (`usemtl`, or `g` without any usemtl)
  std::string mtllib;                       // the first word after `mtllib`, or empty
  size_t triangles() const { return triangle_material.size(); }
};

// Parses `path` into `out`; false when the file is not in the subset (or cannot be read).
bool parse_obj_subset(const std::string& path, ObjText& out);

// Builds the mesh as read_mesh does from OpenMesh's result (vertices, add_face per polygon,
// materials and their `mtllib` colours, normals). False when TriMesh refused a polygon (a
// non-manifold mesh): the caller then takes OpenMesh's path, which reports it.
bool mesh_from_obj(const ObjText& text, const std::string& path, Mesh& out);

}  // namespace rig::detail
