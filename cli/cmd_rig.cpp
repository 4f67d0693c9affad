// rigmap subcommands: pose, rig (from-obj, actor, character); and the mesh / rig part of `rigmap
// info`.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>

#include "commands.h"
#include "rig/bind.h"
#include "rig/compact_actor.h"
#include "rig/compact_character.h"
#include "rig/error.h"
#include "rig/evaluator.h"
#include "rig/mesh_io.h"
#include "rig/rig.h"
#include "rig/rig_io.h"
#include "rig/sequence_source.h"
#include "sequence/sequence_io.h"

namespace fs = std::filesystem;

namespace cli {

namespace {

struct PoseOptions {
  std::string rig;
  std::string params;
  int64_t frame = 0;
  std::vector<std::string> set;
  std::string output;
  std::string data_root;
};

void run_pose(const PoseOptions& options, const GlobalOptions& global) {
  rig::LoadOptions load;
  load.data_root = data_root_or_default(options.data_root);
  const rig::Rig target_rig = rig::load_rig(options.rig, load);
  const auto& names = target_rig.parameter_names();
  Eigen::VectorXd parameters = target_rig.default_parameters();
  if (!options.params.empty()) {
    const retarget::Sequence track = rig::load_sequence(options.params);
    const int row = track.row_of_frame(options.frame);
    if (row < 0) {
      throw UsageError("--frame " + std::to_string(options.frame) + ": " + options.params +
                       " has no such frame (" + std::to_string(track.num_frames()) + " frames" +
                       (track.frames.empty() ? ""
                                             : ", " + std::to_string(track.frames.front()) + ".." +
                                                   std::to_string(track.frames.back())) +
                       ")");
    }
    const rig::BoundTrack bound = rig::bind_track(track, target_rig, options.params);
    if (!track.is_valid(row) && !global.quiet) {
      std::fprintf(stderr,
                   "rigmap: note: frame %lld of %s is marked invalid; posing it as stored\n",
                   static_cast<long long>(options.frame), options.params.c_str());
    }
    parameters = bound.parameters.row(row).transpose();
    if (global.verbose) {
      std::fprintf(stderr, "rigmap: %s %s\n", options.params.c_str(),
                   bound.summary(target_rig).c_str());
      for (const auto& name : bound.undriven_parameters()) {
        std::fprintf(stderr, "  not driven: %s\n", name.c_str());
      }
    }
  }
  for (const std::string& assignment : options.set) {
    const auto eq = assignment.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw UsageError("--set " + assignment + ": expected name=value");
    }
    const std::string name = assignment.substr(0, eq);
    const int index = target_rig.parameter_index(name);
    if (index < 0) {
      std::string list;
      for (size_t i = 0; i < names.size() && i < 12; ++i) list += (i ? ", " : "") + names[i];
      throw UsageError("--set " + assignment + ": the rig has no parameter '" + name +
                       "' (it has " + list + (names.size() > 12 ? ", ..." : "") + ")");
    }
    char* end = nullptr;
    const double value = std::strtod(assignment.c_str() + eq + 1, &end);
    if (end == assignment.c_str() + eq + 1 || *end != '\0' || !std::isfinite(value)) {
      throw UsageError("--set " + assignment + ": the value is not a finite number");
    }
    parameters[index] = value;
  }
  rig::Evaluator evaluator(target_rig);
  const rig::Mesh& mesh = evaluator.evaluate(parameters);
  for (const rig::ClampReport& clamp : evaluator.clamp_reports()) {
    if (!global.quiet) {
      std::fprintf(stderr, "rigmap: warning: %s = %g clamped to [%g, %g]\n",
                   clamp.parameter.c_str(), clamp.value, clamp.min, clamp.max);
    }
  }
  rig::write_obj(mesh, options.output);
  if (!global.quiet) {
    std::printf("wrote %s (%zu vertices, %zu triangles)\n", options.output.c_str(),
                mesh.trimesh.n_vertices(), mesh.trimesh.n_faces());
  }
}

void print_mesh_summary(const rig::Mesh& mesh) {
  const rig::TriMesh& trimesh = mesh.trimesh;
  std::printf("  vertices   %zu\n  triangles  %zu\n", trimesh.n_vertices(), trimesh.n_faces());
  if (trimesh.n_vertices()) {
    Eigen::Vector3f low = Eigen::Vector3f::Constant(1e30f), high = -low;
    for (auto vertex : trimesh.vertices()) {
      const auto& point = trimesh.point(vertex);
      for (int k = 0; k < 3; ++k) {
        low[k] = std::min(low[k], point[k]);
        high[k] = std::max(high[k], point[k]);
      }
    }
    std::printf("  bounds     [%g, %g, %g] .. [%g, %g, %g]\n", low.x(), low.y(), low.z(), high.x(),
                high.y(), high.z());
  }
  std::vector<size_t> count(mesh.materials.size(), 0);
  for (uint16_t material : mesh.face_material)
    if (material < count.size()) ++count[material];
  std::printf("  groups     %zu\n", mesh.materials.size());
  for (size_t i = 0; i < mesh.materials.size(); ++i) {
    const auto& color = mesh.materials[i].color;
    std::printf("    %-20s %8zu triangles  colour %.2f %.2f %.2f\n", mesh.materials[i].name.c_str(),
                count[i], color[0], color[1], color[2]);
  }
}

void print_rig(const std::string& spec, const rig::Rig& r) {
  std::printf("%s: rig '%s'\n", spec.c_str(), r.name.c_str());
  print_mesh_summary(r.neutral());
  std::printf("  controls   %zu\n", r.controls.size());
  for (const rig::Control& c : r.controls) {
    std::printf("    %-16s %-8s [%g, %g] default %g  drives", c.name.c_str(),
                c.group.empty() ? "-" : c.group.c_str(), c.min, c.max, c.default_value);
    for (const rig::Drive& d : c.drives) std::printf(" %s", d.shape.c_str());
    for (const rig::Joint& j : r.joints)
      for (const rig::JointRotation& rot : j.rotations)
        if (rot.driver == c.name) std::printf(" joint:%s", j.name.c_str());
    std::printf("\n");
  }
  std::printf("  shapes     %zu\n", r.shapes.size());
  for (const rig::Blendshape& s : r.shapes) {
    std::printf("    %-24s %8zu vertices", s.name.c_str(), s.vertices.size());
    if (!s.combination.empty()) {
      std::printf("  combination of");
      for (const auto& in : s.combination) std::printf(" %s", in.c_str());
    }
    std::printf("\n");
  }
  std::printf("  joints     %zu\n", r.joints.size());
  for (const rig::Joint& j : r.joints) {
    std::printf("    %-16s pivot [%g, %g, %g] %zu vertices, driven by", j.name.c_str(), j.pivot.x(),
                j.pivot.y(), j.pivot.z(), j.vertices.size());
    for (const rig::JointRotation& rot : j.rotations) std::printf(" %s", rot.driver.c_str());
    std::printf("\n");
  }
  std::printf("  parameters %zu (%s)\n", r.parameter_names().size(),
              r.controls.empty() ? "blendshape weights, bound by name" : "controls");
}

}  // namespace

void add_rig_commands(CLI::App& app, const GlobalOptions& global) {
  auto pose_opts = std::make_shared<PoseOptions>();
  CLI::App* pose = app.add_subcommand(
      "pose",
      "Pose a rig with one frame of a parameter sequence (or --set values) and write the "
      "mesh with normals as OBJ");
  pose->add_option("--rig", pose_opts->rig, kRigOptionHelp)->required();
  pose->add_option("--params", pose_opts->params,
                   "Parameter sequence (any sequence format), bound to the rig's "
                   "parameters by channel name");
  pose->add_option("--frame", pose_opts->frame, "Frame index in --params (default 0)");
  pose->add_option("--set", pose_opts->set,
                   "name=value: set one parameter (repeatable; after --params)");
  pose->add_option("-o,--output", pose_opts->output, "Output .obj")->required();
  pose->add_option("--data-root", pose_opts->data_root, kDataRootOptionHelp);
  pose->callback([pose_opts, &global]() { run_pose(*pose_opts, global); });

  CLI::App* rigcmd = app.add_subcommand(
      "rig", "Make rigs: an OBJ folder's description, the compact actor and character");
  rigcmd->require_subcommand(1);
  auto dir = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  CLI::App* from_obj = rigcmd->add_subcommand(
      "from-obj", "Write the rig description of a folder of OBJs (a neutral + one OBJ per shape)");
  from_obj->add_option("DIR", *dir, "Folder of OBJs")->required();
  from_obj->add_option("-o,--output", *out, "Output .rig.json")->required();
  from_obj->callback([dir, out, &global]() {
    rig::write_obj_folder_rig_json(*dir, *out);
    if (!global.quiet) std::printf("wrote %s\n", out->c_str());
  });
  auto ict = std::make_shared<std::string>();
  auto actor_dir = std::make_shared<std::string>();
  auto actor = std::make_shared<rig::CompactActorOptions>();
  CLI::App* actor_cmd = rigcmd->add_subcommand(
      "actor",
      "Make the compact ICT actor (builtin:ict-actor, rig/data/ict-actor) from ICT-FaceKit");
  actor_cmd->add_option("ICT_DIR", *ict, "The ICT-FaceKit folder")->required();
  actor_cmd->add_option("-o,--output", *actor_dir, "Output folder")->required();
  actor_cmd->add_option("--vertices", actor->target_vertices, "Vertices after decimation")
      ->capture_default_str();
  actor_cmd->callback([ict, actor_dir, actor, &global]() {
    rig::make_compact_actor(*ict, *actor_dir, *actor);
    if (!global.quiet) std::printf("wrote %s\n", actor_dir->c_str());
  });
  auto character_dir = std::make_shared<std::string>();
  auto character = std::make_shared<rig::CompactCharacterOptions>();
  CLI::App* character_cmd = rigcmd->add_subcommand(
      "character",
      "Make the compact stylised ICT character (builtin:ict-character, rig/data/ict-character) "
      "from ICT-FaceKit");
  character_cmd->add_option("ICT_DIR", *ict, "The ICT-FaceKit folder")->required();
  character_cmd->add_option("-o,--output", *character_dir, "Output folder")->required();
  character_cmd->add_option("--vertices", character->target_vertices, "Vertices after decimation")
      ->capture_default_str();
  character_cmd->callback([ict, character_dir, character, &global]() {
    rig::make_compact_character(*ict, *character_dir, *character);
    if (!global.quiet) std::printf("wrote %s\n", character_dir->c_str());
  });
}

bool print_mesh_or_rig_info(const std::string& path, const GlobalOptions& global,
                            const std::string& data_root) {
  std::string ext = fs::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  std::error_code ec;
  const bool is_rig = path.rfind("builtin:", 0) == 0 || fs::is_directory(path, ec) ||
                      ext == ".json" || ext == ".glb" || ext == ".gltf";
  const bool is_mesh = ext == ".obj" || ext == ".ply" || ext == ".off";
  if (!is_rig && !is_mesh) return false;
  if (is_mesh) {
    const rig::Mesh mesh = rig::read_mesh(path);
    if (!global.quiet) {
      std::printf("%s: mesh\n", path.c_str());
      print_mesh_summary(mesh);
    }
    return true;
  }
  rig::LoadOptions load;
  load.data_root = data_root_or_default(data_root);
  const rig::Rig loaded = rig::load_rig(path, load);
  if (!global.quiet) print_rig(path, loaded);
  return true;
}

}  // namespace cli
