#pragma once
// How known materials look: one table by material name, applied when a mesh's materials are
// read (OBJ + MTL), so a model whose MTL was written for a real-time shader renders as intended.
//
// The table knows ICT-FaceKit's materials (generic_neutral_mesh.obj's usemtl groups, see
// ICTFaceModelMaterial.mtl). Their MTL gives every part the same grey and the eye cards
// (occlusion, lacrimal fluid, eye blend) an opaque mid grey: those cards are helpers for Unreal's
// Digital Human eye shader (ambient occlusion in the eye corners, a wet film, a blend into the
// skin) and are left out here, as ICT's own figures show the eyes. The eyelash strips are drawn
// dark and alpha-blended. M_Lips is not ICT's: it is the lip region of the compact actor
// (rig/compact_actor.h), which has its lips as their own faces where the full mesh has them
// painted (below), in the same colour. A material the table does not know keeps what its MTL says.
//
//   name                      colour (linear RGB)    specular shininess opacity drawn
//   M_Face, M_BackHead        0.72 0.50 0.40         0.10     16        1       yes
//   M_Lips                    0.62 0.30 0.28         0.10     16        1       yes
//   M_GumsTongue              0.50 0.14 0.15         0.30     40        1       yes
//   M_Teeth                   0.86 0.83 0.74         0.40     48        1       yes
//   M_ScleraLeft/Right        0.88 0.86 0.82         0.60     64        1       yes
//   M_IrisLeft/Right          0.22 0.12 0.06         0.02     24        1       yes
//   M_EyeLashes               0.06 0.045 0.035       0.00     8         0.3     yes (blended)
//   M_EyeOcclusion            -                      -        -         -       no
//   M_LacrimalFluid           -                      -        -         -       no
//   M_EyeBlend                -                      -        -         -       no
//
// Painted regions (Mesh::vertex_tint), found on the neutral's geometry when its materials are read:
// - eyes: ICT's iris mesh is an inner eyeball meant for a texture and its sclera mesh an outer
//   shell whose cornea is meant to be clear. Around each eye's axis (from the iris mesh's centre
//   to the centroid of its flat front disk) the sclera is clear within 0.55 cm (a 0.1 cm ramp),
//   the iris is dark within 0.2 cm (the pupil) and darker towards its rim (the limbal ring).
// - lips: on M_Face, the vertices inside the outer lip contour (iBUG-68 landmarks 48..59 in ICT's
//   vertex_indices.json, ICT vertex indices 5708 5695 2081 0 4275 6200 6213 6346 6461 5518 5957
//   5841; used when the mesh has M_Face and at least 9409 vertices, ICT's face region) seen from
//   the front (x, y) and within 1.2 cm of the contour's depth are tinted to M_Lips' colour,
//   feathered over 0.15 cm outside the contour (ict_lip_weights). The compact actor, whose
//   decimation renumbers and removes those vertices, is not painted: its lips are M_Lips faces.

#include <string>
#include <vector>

#include "rig/mesh.h"

namespace rig {

// The table's entry for `name`, or nullptr when the table does not know it.
const Material* known_material(const std::string& name);

// Replaces every material the table knows by its entry (the name is kept); leaves the others.
void apply_known_materials(std::vector<Material>& materials);

// The lip region of ICT-FaceKit's neutral (the lips above) as a weight per vertex: 1 inside the
// contour, falling to 0 over 0.15 cm outside it; empty when `mesh` is not ICT's (no M_Face, or
// fewer than 9409 vertices) or nothing lies inside. paint_known_regions tints by it; the compact
// actor makes its M_Lips faces from it.
std::vector<float> ict_lip_weights(const Mesh& mesh);

// The iris and sclera vertices that the eyes' painting above resolves: those in front of each
// eye's centre within 0.7 cm of its axis (pupil, limbal ring, clear cornea), sorted. The compact
// actor keeps them all, so its eyes are painted as the full mesh's are.
std::vector<int> painted_eye_vertices(const Mesh& mesh);

// Paints the regions above into mesh.vertex_tint (left empty when none applies). Needs the
// materials and face_material; positions are the neutral's.
void paint_known_regions(Mesh& mesh);

}  // namespace rig
