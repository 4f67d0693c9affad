#pragma once
// The rig cache of OBJ folders: a binary copy of what import_obj_folder built (the neutral's
// positions and polygons, materials, sparse shape deltas), named by a hash of the contents of
// every input file, so a changed file is a different name and a stale copy is never read.

#include <string>

#include "obj_subset.h"
#include "rig/rig.h"

namespace rig::detail {

// The cache folder: `configured` when not empty, else the environment variable RIGMAP_CACHE_DIR;
// empty means no cache.
std::string rig_cache_dir(const std::string& configured);

// The cache file of an OBJ folder under `cache_dir`: a 128-bit XXH3 hash of the cache format,
// the tolerance, and the name, size and bytes of every .obj and .mtl file in the folder, in name
// order (the timestamps play no part).
std::string rig_cache_file(const std::string& cache_dir, const std::string& obj_dir,
                           double tolerance);

// Reads a cache file into `out` (neutral mesh with recomputed normals, shapes); false when there
// is none or it is not a complete, consistent cache file (it is then rebuilt).
bool read_rig_cache(const std::string& file, Rig& out);

// Writes the cache file through rigmap::write_file_atomically (concurrent writers each write a
// complete temporary and rename it; readers see the old state or a whole file). `neutral` is the
// parsed neutral whose polygons rebuild the same triangles. Failures are ignored: the cache only
// saves time.
void write_rig_cache(const std::string& file, const ObjText& neutral, const Rig& rig);

}  // namespace rig::detail
