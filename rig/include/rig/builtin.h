#pragma once
// The two built-in faces, generated deterministically in code (no file needed).
//
// builtin_actor(): a human head (about 19k vertices, cm, +y up, +z forward, the actor's left at
//   +x) with ARKit-named blendshapes (ARKit's own camelCase names: jawOpen, mouthSmileLeft,
//   eyeBlinkLeft, eyeLookInLeft, ...) and no controls: its parameters are the shape weights, so a
//   Live Link Face take binds to it by name.
// builtin_character(): a stylised head with other proportions and its own topology (about 12k
//   vertices) and a slider/handle rig whose controls are not ARKit-named: mouth_open (a jaw joint
//   plus a corrective), smile (-1..1, frown below 0), brows (-1..1), blink_L, blink_R, eyes_x,
//   eyes_y (the eyes are separate parts rotated by joints), pucker.
// Both have materials skin, lips, brow, sclera, iris, pupil, teeth and mouth (the dark interior).
// builtin_ict_actor(): the compact human actor derived from ICT-FaceKit (rig/compact_actor.h),
//   read from the checked-in rig/data/ict-actor/ict-actor.rig.json (under rig_data_dir()), with
//   the 51 ARKit-named shapes ICT has (no tongueOut) and ICT's materials plus M_Lips
//   (rig/materials.h); the command line's default face for a source performance.
// builtin_ict_character(): the compact stylised character derived from ICT-FaceKit
//   (rig/compact_character.h), read from rig/data/ict-character/ict-character.rig.json: controls
//   named like builtin_character()'s (plus mouth_side, sneer, cheek_puff) driving ICT's expression
//   shapes, combination correctives and its own materials; the default character.

#include <string>

#include "rig/rig.h"

namespace rig {

Rig builtin_actor();
Rig builtin_character();
Rig builtin_ict_actor();
Rig builtin_ict_character();
// name: "actor", "character", "ict-actor" or "ict-character"; throws InputError otherwise.
Rig builtin_rig(const std::string& name);

// The folder of the rig data checked into the repository (rig/data): $RIGMAP_RIG_DATA_DIR when
// set, else the source tree's rig/data.
std::string rig_data_dir();

}  // namespace rig
