#pragma once
// The triangle mesh that rig/ evaluates and render/ draws.
//
// Positions and vertex normals live in an OpenMesh TriMesh (float, contiguous: points() and
// vertex_normals() are #V x 3 arrays that the renderer uploads as they are). Faces are triangles
// (polygons are triangulated on load); each face has a material index, kept from the OBJ
// groups / materials, so the renderer can colour skin, eyes and teeth.

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace rig {

struct MeshTraits : public OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3f;
  using Normal = OpenMesh::Vec3f;
  VertexAttributes(OpenMesh::Attributes::Normal);
  FaceAttributes(OpenMesh::Attributes::Normal);
};
using TriMesh = OpenMesh::TriMesh_ArrayKernelT<MeshTraits>;

// How a part of the face looks. Colours are linear RGB in [0, 1].
struct Material {
  std::string name;  // OBJ group / material name ("skin", "sclera", ...)
  std::array<float, 3> color{0.8f, 0.8f, 0.8f};
  float specular = 0.25f;   // Blinn-Phong specular strength
  float shininess = 32.0f;  // Blinn-Phong exponent
  float opacity = 1.0f;     // below 1: alpha-blended, drawn after the opaque parts
  bool visible = true;      // false: not drawn (a shading helper such as an eye-occlusion card)
};

struct Mesh {
  TriMesh trimesh;                      // #V positions and vertex normals, #F triangles
  std::vector<uint16_t> face_material;  // #F indices into materials
  std::vector<Material> materials;      // at least one
  // Empty, or #V RGBA factors of the material's colour and opacity at each vertex (interpolated
  // over the triangles): painted regions of one material, such as the lips on the skin or the
  // clear cornea of an eyeball (rig/materials.h). A part with a factor alpha below 1 is blended.
  std::vector<std::array<float, 4>> vertex_tint;
};

}  // namespace rig
