// Rig evaluation speed: the ICT-FaceKit head (26,719 vertices, 57 shapes) driven by the weights of
// a real Live Link Face take, with vertex normals, on one core; against a dense evaluation (every
// vertex of every shape) in the same run. Prints figures; asserts nothing.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "rig/evaluator.h"
#include "rig/rig.h"
#include "sequence/channel_names.h"
#include "sequence/sequence_io.h"

namespace fs = std::filesystem;

namespace {

// Frames per second of `eval` over the frames, repeated for at least `seconds`.
template <typename F>
double frames_per_second(const std::vector<Eigen::VectorXd>& frames, double seconds, F eval) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  size_t n = 0;
  double checksum = 0.0;
  for (;;) {
    for (const Eigen::VectorXd& w : frames) {
      const rig::Mesh& m = eval(w);
      checksum += m.trimesh.point(OpenMesh::VertexHandle(static_cast<int>(n % 1000)))[1];
      ++n;
    }
    const double dt = std::chrono::duration<double>(clock::now() - t0).count();
    if (dt >= seconds) {
      std::printf("    (%zu evaluations in %.2f s, checksum %.3f)\n", n, dt, checksum);
      return n / dt;
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  const std::string data = argc > 1 ? argv[1] : RIGMAP_SHARED_DATA;
  const std::string ict = data + "/ict-facekit";
  const std::string take = data + "/livelinkface/alex_rom_3.csv";
  if (!fs::is_directory(ict) || !fs::exists(take)) {
    std::printf("bench_rig: skipped: needs %s and %s\n", ict.c_str(), take.c_str());
    return 0;
  }
  const rig::Rig r = rig::load_rig(ict);
  const retarget::Sequence s = retarget::read_sequence(take);
  const auto& names = r.parameter_names();
  const retarget::ChannelBinding b = retarget::bind_channels(s.channels, names);
  std::vector<Eigen::VectorXd> frames;
  double active = 0.0;
  for (int row = 0; row < s.num_frames(); ++row) {
    if (!s.is_valid(row)) continue;
    Eigen::VectorXd w = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(names.size()));
    for (size_t t = 0; t < names.size(); ++t)
      if (b.source_of_target[t] >= 0)
        w[static_cast<Eigen::Index>(t)] = s.values(row, b.source_of_target[t]);
    active += static_cast<double>((w.array() != 0.0).count());
    frames.push_back(w);
  }
  size_t sparse_entries = 0;
  for (const rig::Blendshape& sh : r.shapes) sparse_entries += sh.vertices.size();
  std::printf(
      "bench_rig: %s: %zu vertices, %zu triangles, %zu shapes (%zu sparse delta entries, "
      "%.1f%% of dense)\n",
      ict.c_str(), r.neutral().trimesh.n_vertices(), r.neutral().trimesh.n_faces(), r.shapes.size(),
      sparse_entries,
      100.0 * sparse_entries / double(r.shapes.size() * r.neutral().trimesh.n_vertices()));
  std::printf(
      "  take %s: %zu valid frames, %d of %zu shapes bound by name, %.1f non-zero weights per "
      "frame\n",
      take.c_str(), frames.size(), b.num_bound(), names.size(), active / frames.size());
  rig::Evaluator sparse(r), dense(r);
  std::printf("  sparse evaluate (positions + normals), one core:\n");
  const double fs_sparse = frames_per_second(
      frames, 3.0,
      [&](const Eigen::VectorXd& w) -> const rig::Mesh& { return sparse.evaluate(w); });
  std::printf("    %.0f frames/s (%.3f ms/frame)\n", fs_sparse, 1e3 / fs_sparse);
  std::printf("  dense evaluate (every vertex of every shape, positions + normals), one core:\n");
  const double fs_dense = frames_per_second(
      frames, 3.0,
      [&](const Eigen::VectorXd& w) -> const rig::Mesh& { return dense.evaluate_dense(w); });
  std::printf("    %.0f frames/s (%.3f ms/frame)\n", fs_dense, 1e3 / fs_dense);
  std::printf("  sparse / dense speed ratio: %.2fx; goal 1000 frames/s: %s\n", fs_sparse / fs_dense,
              fs_sparse >= 1000.0 ? "met" : "NOT met");
  return 0;
}
