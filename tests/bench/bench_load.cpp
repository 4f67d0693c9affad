// Rig loading speed: the ICT-FaceKit folder (a neutral and 57 shape OBJs) imported by rigmap's
// OBJ parser, against today's reader (every file through OpenMesh, one after the other, as the
// importer did before) in the same run. Prints wall and CPU seconds and the ratio; asserts
// nothing but that both rigs have the same shapes.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <string>
#include <vector>

#include "rig/mesh_io.h"
#include "rig/rig_io.h"

namespace fs = std::filesystem;

namespace {

struct Times {
  double wall = 0.0, cpu = 0.0;
};

template <typename F>
Times timed(F f) {
  const auto w0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  f();
  return {std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count(),
          double(std::clock() - c0) / CLOCKS_PER_SEC};
}

// Today's reader: the folder importer as it was, every OBJ through OpenMesh.
rig::Rig import_with_openmesh(const std::string& dir) {
  std::vector<fs::path> objs;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".obj") objs.push_back(e.path());
  std::sort(objs.begin(), objs.end());
  rig::Rig r;
  for (const fs::path& p : objs)
    if (p.stem().string().find("neutral") != std::string::npos)
      r.neutral_mesh = rig::read_mesh_with_openmesh(p.string());
  for (const fs::path& p : objs) {
    const std::string stem = p.stem().string();
    if (stem.find("neutral") != std::string::npos || stem.rfind("identity", 0) == 0) continue;
    r.shapes.push_back(rig::blendshape_from_meshes(stem, r.neutral_mesh,
                                                   rig::read_mesh_with_openmesh(p.string()),
                                                   p.string(), rig::LoadOptions{}.delta_tolerance));
  }
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string data = argc > 1 ? argv[1] : RIGMAP_SHARED_DATA;
  const std::string ict = data + "/ict-facekit";
  if (!fs::is_directory(ict)) {
    std::printf("bench_load: skipped: needs %s\n", ict.c_str());
    return 0;
  }
  rig::Rig ours, theirs;
  (void)timed([&] { ours = rig::import_obj_folder(ict); });  // warm the page cache
  Times best{1e9, 1e9};
  for (int k = 0; k < 3; ++k) {
    const Times t = timed([&] { ours = rig::import_obj_folder(ict); });
    best.wall = std::min(best.wall, t.wall);
    best.cpu = std::min(best.cpu, t.cpu);
  }
  // With a cache: a fresh cache folder, one load that writes it, then the best of 3 reads.
  const fs::path cache =
      fs::temp_directory_path() / ("bench_load_cache_" + std::to_string(getpid()));
  rig::LoadOptions cached_options;
  cached_options.cache_dir = cache.string();
  rig::Rig cached;
  const Times write = timed([&] { cached = rig::import_obj_folder(ict, cached_options); });
  Times hit{1e9, 1e9};
  for (int k = 0; k < 3; ++k) {
    const Times t = timed([&] { cached = rig::import_obj_folder(ict, cached_options); });
    hit.wall = std::min(hit.wall, t.wall);
    hit.cpu = std::min(hit.cpu, t.cpu);
  }
  fs::remove_all(cache);
  const Times om = timed([&] { theirs = import_with_openmesh(ict); });
  bool same = ours.shapes.size() == theirs.shapes.size();
  for (size_t i = 0; same && i < ours.shapes.size(); ++i)
    same = ours.shapes[i].vertices == theirs.shapes[i].vertices &&
           ours.shapes[i].deltas == theirs.shapes[i].deltas &&
           cached.shapes[i].vertices == theirs.shapes[i].vertices &&
           cached.shapes[i].deltas == theirs.shapes[i].deltas;
  std::printf(
      "bench_load: %s: %zu vertices, %zu shapes; same shapes (ours, cached) as OpenMesh's: %s\n",
      ict.c_str(), ours.neutral().trimesh.n_vertices(), ours.shapes.size(), same ? "yes" : "NO");
  std::printf("  OpenMesh reader (today's, one file after another): %.3f s wall, %.3f s cpu\n",
              om.wall, om.cpu);
  std::printf("  rigmap OBJ parser (best of 3):                      %.3f s wall, %.3f s cpu\n",
              best.wall, best.cpu);
  std::printf("  speed-up %.1fx wall, %.1fx cpu; goal <= 1.0 s wall: %s\n", om.wall / best.wall,
              om.cpu / best.cpu, best.wall <= 1.0 ? "met" : "NOT met");
  std::printf(
      "  with the rig cache: first load (writes it) %.3f s wall; cached (best of 3) %.3f s "
      "wall, %.3f s cpu\n",
      write.wall, hit.wall, hit.cpu);
  std::printf("  speed-up %.1fx wall against OpenMesh; goal <= 0.2 s wall: %s\n",
              om.wall / hit.wall, hit.wall <= 0.2 ? "met" : "NOT met");
  return same ? 0 : 1;
}
