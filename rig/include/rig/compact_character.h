#pragma once
// A compact stylised character derived from ICT-FaceKit (MIT), small enough to check into the
// repository: builtin:ict-character, rigmap's default character (the retargeting target).
//
// From the ICT-FaceKit folder:
// 1. identity: ICT's neutral moved along its ten identity components with large weights
//    (CompactCharacterOptions::identity), a face that is not ICT's generic one;
// 2. stylisation S, a smooth deterministic deformation of space (cm, +y up, +z forward), applied
//    in this order to every point:
//    - the eyes: a radial magnification about each eyeball's centre (the centre of its sclera's
//      bounding box), p += eye_scale * exp(-|p - c|^2 / (2 eye_radius^2)) * (p - c) for both eyes
//      at once: each eyeball stays a sphere (its radius r times 1 + eye_scale *
//      exp(-r^2 / (2 eye_radius^2))), its socket and lids with it;
//    - the nose: the same with a negative factor (nose_scale) about the nose tip (the frontmost
//      skin vertex), a smaller nose;
//    - the forehead and cranium: above `brow` cm over the eyes' centre the head grows taller,
//      y += forehead * (y - y0) * smoothstep(y0, y0 + 8, y), and wider, x *= 1 + cranium *
//      smoothstep(y0, y0 + 10, y);
//    - the jaw: from `jaw_top` to `jaw_bottom` cm below the eyes' centre the head narrows,
//      x *= 1 - jaw * smoothstep(...), a narrower jaw (and neck) and a pointed chin;
//    every factor is a smooth function, so the deformation folds nothing;
// 3. the compact actor's decimation (rig/compact_actor.h: eye cards dropped, M_Lips, the eyes'
//    painted fronts kept, OpenMesh's quadric decimater) of the stylised neutral to
//    `target_vertices`;
// 4. ICT expression shapes carried over by vertex correspondence through the stylisation: a
//    shape's delta at a kept vertex is S(p + d) - S(p) (p the identity's position, d ICT's delta);
// 5. an artist-style slider rig named like builtin:character's controls (mouth_open, smile,
//    pucker, brows, blink_L, blink_R, eyes_x, eyes_y; plus mouth_side, sneer and cheek_puff),
//    each driving several ICT shapes through driven keys (piecewise-linear curves), and
//    combination (corrective) shapes: an open smile lifts the upper lip (smile_open_L/R, made of
//    ICT's mouthUpperUp), an open pucker rounds into a funnel (pucker_open, of mouthFunnel);
// 6. its own materials (skin, lips, irises, sclera, teeth, lashes) in the rig's `materials`.
//
// Writes OUT_DIR/ict-character.obj and OUT_DIR/ict-character.rig.json (sparse deltas rounded to
// 1e-4 cm, deltas below 5e-4 cm dropped). The same inputs give the same bytes.

#include <array>
#include <string>

namespace rig {

struct CompactCharacterOptions {
  size_t target_vertices = 7000;  // after decimation (eyes, teeth and gums included)
  // Weights of ICT's identity000..identity009.
  std::array<double, 10> identity = {0.8, 2.0, 1.5, 1.5, 1.0, -1.0, -1.5, -1.5, 1.0, 0.0};
  double eye_scale = 0.30;    // the eyeballs' magnification at their centres
  double eye_radius = 2.2;    // cm, the magnification's Gaussian radius
  double nose_scale = -0.12;  // the nose's (negative: smaller)
  double nose_radius = 2.0;   // cm
  double brow = 2.0;          // cm above the eyes' centre where the forehead starts
  double forehead = 0.22;     // the forehead's extra height per cm above `brow` (at full ramp)
  double cranium = 0.10;      // the cranium's extra width at the top
  double jaw_top = 5.0;       // cm below the eyes' centre where the jaw starts narrowing
  double jaw_bottom = 13.0;   // cm below the eyes' centre where it is narrowest
  double jaw = 0.22;          // the jaw's narrowing there
};

// Throws InputError naming the file when the ICT folder lacks a file it needs.
void make_compact_character(const std::string& ict_dir, const std::string& out_dir,
                            const CompactCharacterOptions& options = {});

}  // namespace rig
