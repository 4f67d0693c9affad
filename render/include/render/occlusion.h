#pragma once
// Ambient occlusion baked per vertex, for the studio look (render/look.h): how much of the sky
// above each vertex's tangent plane its own mesh leaves open, 1 open, 0 closed.
//
// Each vertex casts the same `rays` directions (a Fibonacci spiral over the hemisphere, cosine
// weighted, turned about the normal by an angle fixed by the vertex's index) from just above its
// surface against the mesh's visible opaque triangles (not those painted clear) (a bounding-volume
// hierarchy), up to `radius` times the bounding box's diagonal; the open fraction is then averaged
// once with the vertex's one-ring. Every vertex is computed alone in a fixed order of operations,
// so the result is the same bits on every run and for any thread count
// (rigmap::parallel_for_chunks).
//
// neutral_occlusion bakes a rig's neutral once: with a cache folder (the rig cache's,
// RIGMAP_CACHE_DIR) it is kept as DIR/occlusion-<hash>.ao, the hash (SHA-256) over the format,
// the options, the positions, the triangles and which of them occlude, so that a changed mesh is
// a new entry; without one it is computed (and kept for the process) in memory.

#include <string>
#include <vector>

#include "rig/mesh.h"
#include "rig/rig.h"

namespace render {

struct OcclusionOptions {
  int rays = 48;         // directions per vertex
  float radius = 0.12f;  // ray length, times the bounding box's diagonal
};

// #V values in [0, 1]; vertices of hidden parts are 1. Normals are the mesh's area-weighted
// ones, computed here from the positions.
std::vector<float> bake_occlusion(const rig::Mesh& mesh, const OcclusionOptions& options = {});

// The cache entry of `mesh`'s occlusion under `cache_dir` (a path; not checked).
std::string occlusion_cache_file(const std::string& cache_dir, const rig::Mesh& mesh,
                                 const OcclusionOptions& options = {});

struct NeutralOcclusion {
  std::vector<float> values;  // #V of the neutral
  enum class From { baked, cache_file, memory } from = From::baked;
  std::string cache_file;  // the entry read or written ("" without a cache folder)
};

// The occlusion of `rig`'s neutral. cache_dir empty: the environment variable RIGMAP_CACHE_DIR;
// neither: no file. A missing, truncated or unwritable entry is baked (and written when it can
// be); the values are the same either way.
NeutralOcclusion neutral_occlusion(const rig::Rig& rig, const std::string& cache_dir = "",
                                   const OcclusionOptions& options = {});

}  // namespace render
