// rigmap subcommand solve: --rig RIG --mesh POSED.obj | --meshes DIR -o OUT.csv, the control
// values whose posed mesh is closest to each target mesh (rig::solve_rig_sequence).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "commands.h"
#include "progress.h"
#include "rig/error.h"
#include "rig/mesh_io.h"
#include "rig/rig.h"
#include "rig/solve.h"
#include "sequence/sequence_io.h"

namespace cli {

namespace {

namespace fs = std::filesystem;

struct SolveCommandOptions {
  std::string rig, mesh, meshes, output, data_root;
  double smoothness = 0.0;
  double fps = 30.0;
};

std::string short_number(double v) {
  if (!std::isfinite(v)) return "-";
  char s[64];
  std::snprintf(s, sizeof s, "%.4g", v);
  return s;
}

void run_solve(const SolveCommandOptions& o, const GlobalOptions& g) {
  if (o.mesh.empty() == o.meshes.empty())
    throw UsageError("give one of --mesh POSED.obj or --meshes DIR");
  {
    std::string e = fs::path(o.output).extension().string();
    if (e != ".csv" && e != ".anim")
      throw UsageError("-o " + o.output + ": expected a .csv or .anim file");
  }
  rig::LoadOptions load_options;
  load_options.data_root = data_root_or_default(o.data_root);
  const rig::Rig r = rig::load_rig(o.rig, load_options);
  std::vector<std::string> files;
  if (!o.mesh.empty()) {
    files.push_back(o.mesh);
  } else {
    std::error_code ec;
    if (!fs::is_directory(o.meshes, ec))
      throw UsageError("--meshes " + o.meshes + ": not a folder");
    for (const auto& e : fs::directory_iterator(o.meshes)) {
      std::string ext = e.path().extension().string();
      std::transform(ext.begin(), ext.end(), ext.begin(),
                     [](unsigned char c) { return std::tolower(c); });
      if (e.is_regular_file() && (ext == ".obj" || ext == ".ply" || ext == ".off"))
        files.push_back(e.path().string());
    }
    std::sort(files.begin(), files.end());
    if (files.empty())
      throw UsageError("--meshes " + o.meshes + ": holds no .obj, .ply or .off mesh");
  }
  std::vector<Eigen::MatrixXd> targets;
  for (const auto& f : files) {
    const rig::Mesh m = rig::read_mesh(f);
    if (m.trimesh.n_vertices() != r.neutral().trimesh.n_vertices())
      throw rig::InputError(
          f, "",
          "has " + std::to_string(m.trimesh.n_vertices()) + " vertices, expected the rig's " +
              std::to_string(r.neutral().trimesh.n_vertices()) + " (same topology)");
    targets.push_back(rig::mesh_positions(m));
  }
  rig::SolveOptions solve_options;
  solve_options.smoothness = o.smoothness;
  std::vector<rig::SolveResult> res;
  Progress progress("solve", static_cast<int64_t>(targets.size()), g.quiet);
  const Eigen::MatrixXd P = rig::solve_rig_sequence(r, targets, solve_options, &res,
                                                    [&](int done) { progress.update(done); });
  progress.finish();
  retarget::Sequence s;
  s.channels = r.parameter_names();
  s.values = P;
  s.fps = o.fps;
  for (size_t i = 0; i < targets.size(); ++i) s.frames.push_back(static_cast<int64_t>(i));
  s.format = "csv";
  retarget::write_sequence(s, o.output);
  double worst = 0.0, rms = 0.0;
  for (const auto& x : res)
    worst = std::max(worst, x.residual_max), rms = std::max(rms, x.residual_rms);
  say(g, "solve: " + std::to_string(targets.size()) +
             " mesh(es), residual rms <= " + short_number(rms) + ", max " + short_number(worst) +
             " (mesh units); wrote " + o.output);
  if (g.verbose)
    for (size_t i = 0; i < files.size(); ++i)
      std::fprintf(stderr, "rigmap: solve: frame %zu = %s (%d iterations, rms %s)\n", i,
                   files[i].c_str(), res[i].iterations, short_number(res[i].residual_rms).c_str());
}

}  // namespace

void add_solve_command(CLI::App& app, const GlobalOptions& global) {
  auto options = std::make_shared<SolveCommandOptions>();
  CLI::App* solve = app.add_subcommand(
      "solve", "Control values whose posed mesh is closest to a target mesh (rig-space solve)");
  solve->add_option("--rig", options->rig, kRigOptionHelp)->required();
  solve->add_option("--mesh", options->mesh, "One posed mesh (OBJ/PLY/OFF) of the rig's topology");
  solve->add_option("--meshes", options->meshes,
                    "A folder of posed meshes, one frame each in name order");
  solve->add_option("-o,--output", options->output, "Control values (.csv or .anim)")->required();
  solve->add_option("--data-root", options->data_root, "Folder for data: paths in rig JSON");
  solve->add_option("--smoothness", options->smoothness,
                    "Weight of |p_t - p_{t-1}|^2 over frames (default 0)");
  solve->add_option("--fps", options->fps, "Frame rate written with the values (default 30)");
  solve->callback([options, &global]() { run_solve(*options, global); });
}

}  // namespace cli
