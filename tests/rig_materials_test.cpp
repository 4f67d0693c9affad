// The table of known materials and the regions it paints (rig/materials.h).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "rig/materials.h"
#include "rig/mesh_io.h"

namespace {

TEST(RigMaterials, TableReplacesKnownNamesAndKeepsOthers) {
  std::vector<rig::Material> m{
      {"skin", {0.1f, 0.2f, 0.3f}, 0.4f, 5.0f}, {"M_EyeLashes"}, {"M_EyeOcclusion"}, {"M_Face"}};
  rig::apply_known_materials(m);
  EXPECT_EQ(m[0].name, "skin");
  EXPECT_FLOAT_EQ(m[0].color[1], 0.2f);
  EXPECT_FLOAT_EQ(m[0].opacity, 1.0f);
  EXPECT_TRUE(m[0].visible);
  EXPECT_EQ(m[1].name, "M_EyeLashes");
  EXPECT_LT(m[1].opacity, 1.0f);
  EXPECT_GT(m[1].opacity, 0.0f);
  EXPECT_TRUE(m[1].visible);
  EXPECT_FALSE(m[2].visible);
  EXPECT_GT(m[3].color[0], m[3].color[2]);  // skin is warm, not the MTL's grey
  EXPECT_EQ(rig::known_material("skin"), nullptr);
  ASSERT_NE(rig::known_material("M_LacrimalFluid"), nullptr);
  EXPECT_FALSE(rig::known_material("M_LacrimalFluid")->visible);
  EXPECT_FALSE(rig::known_material("M_EyeBlend")->visible);
}

TEST(RigMaterials, IctNeutralIsPainted) {
  const std::string obj = std::string(RIGMAP_SHARED_DATA) + "/ict-facekit/generic_neutral_mesh.obj";
  if (!std::filesystem::exists(obj)) GTEST_SKIP() << "ICT-FaceKit is not in ../shared/data";
  const rig::Mesh mesh = rig::read_mesh(obj);
  ASSERT_EQ(mesh.vertex_tint.size(), mesh.trimesh.n_vertices());
  // ICT's vertex ranges (its README): sclera left 21451..22220, iris left 22221..23020.
  int clear = 0, opaque = 0, dark = 0;
  for (int v = 21451; v <= 22220; ++v) (mesh.vertex_tint[v][3] == 0.0f ? clear : opaque) += 1;
  for (int v = 22221; v <= 23020; ++v) dark += mesh.vertex_tint[v][0] < 0.2f;
  EXPECT_GT(clear, 50);    // the cornea
  EXPECT_GT(opaque, 300);  // the white of the eye
  EXPECT_GT(dark, 20);     // the pupil
  // The lip contour's vertex 0 (upper lip, centre) is tinted; the back of the head (9409..) not.
  EXPECT_LT(mesh.vertex_tint[0][1], 0.8f);
  EXPECT_LT(mesh.vertex_tint[0][1], mesh.vertex_tint[0][0]);
  for (int v = 9409; v < 11248; v += 97)
    for (int k = 0; k < 4; ++k) EXPECT_EQ(mesh.vertex_tint[v][k], 1.0f) << v;
  // Unknown meshes get no tint.
  rig::Mesh plain;
  plain.materials = {{"skin"}};
  rig::paint_known_regions(plain);
  EXPECT_TRUE(plain.vertex_tint.empty());
}

}  // namespace
