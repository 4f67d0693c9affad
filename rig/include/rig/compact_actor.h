#pragma once
// A compact human actor derived from ICT-FaceKit (MIT), small enough to check into the repository.
//
// From the ICT-FaceKit folder: the neutral without the shading cards the renderer leaves out
// (rig/materials.h: eye occlusion, lacrimal fluid, eye blend), its lips made faces of their own
// (M_Lips: the skin faces whose corners' mean lip weight, rig::ict_lip_weights, is at least 0.5;
// the full mesh has the same region painted, which decimation would lose with the landmark
// vertices it is found from), decimated with OpenMesh's decimater (quadric error metric, no
// normal flips, the lips' outline kept as a feature) to `target_vertices`; every kept vertex is
// an original ICT vertex (half-edge collapses only), so each shape carries over by vertex
// correspondence: its delta at a kept vertex is the ICT shape's delta at that original vertex.
// The shapes are the ARKit blendshapes that Live Link Face drives, named in ARKit's camelCase
// (ICT's `eyeBlink_L` becomes `eyeBlinkLeft`; ARKit's single `browInnerUp` and `cheekPuff` are
// the sums of ICT's _L and _R pairs; ICT has no `tongueOut`; its cheekRaiser and PupilDilate
// shapes are not ARKit's and are left out): 51 shapes.
//
// Writes OUT_DIR/ict-actor.obj (the decimated neutral, ICT's usemtl groups kept, M_Lips added) and
// OUT_DIR/ict-actor.rig.json (the rig: that neutral and sparse shape deltas, rounded to 1e-4 cm,
// deltas below 5e-4 cm dropped). The same inputs give the same bytes.

#include <string>

namespace rig {

struct CompactActorOptions {
  size_t target_vertices = 7000;  // after decimation (eyes, teeth and gums included)
};

// Throws InputError naming the file when the ICT folder lacks a file it needs.
void make_compact_actor(const std::string& ict_dir, const std::string& out_dir,
                        const CompactActorOptions& options = {});

}  // namespace rig
