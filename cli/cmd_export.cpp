// rigmap export: a rig and a parameter track as a glTF clip (rig/gltf_clip.h).
#include <cstdio>
#include <memory>

#include "commands.h"
#include "rig/gltf_clip.h"
#include "rig/rig.h"
#include "rig/sequence_source.h"

namespace cli {

namespace {

struct ExportOptions {
  std::string rig;
  std::string params;
  std::string output;
  std::string data_root;
};

void run_export(const ExportOptions& options, const GlobalOptions& global) {
  rig::LoadOptions load;
  load.data_root = data_root_or_default(options.data_root);
  const rig::Rig character = rig::load_rig(options.rig, load);
  const retarget::Sequence track = rig::load_sequence(options.params);
  const rig::GltfClipStats stats =
      rig::write_gltf_clip(character, track, options.params, options.output);
  if (!global.quiet) {
    std::printf(
        "wrote %s (%zu bytes: %zu frames at %g fps, %zu morph targets of which %zu sparse, %zu "
        "joints; targets %zu bytes, %zu dense)\n",
        options.output.c_str(), stats.bytes, stats.frames, track.fps, stats.targets,
        stats.sparse_targets, stats.joints, stats.target_bytes, stats.dense_target_bytes);
  }
}

}  // namespace

void add_export_command(CLI::App& app, const GlobalOptions& global) {
  auto options = std::make_shared<ExportOptions>();
  CLI::App* cmd = app.add_subcommand(
      "export",
      "Write a rig posed by a parameter track as a glTF 2.0 clip: the mesh, its shapes as morph "
      "targets, joints as a skin, and one animation with a key per frame");
  cmd->add_option("--rig", options->rig, kRigOptionHelp)->required();
  cmd->add_option("--params", options->params,
                  "Parameter sequence (any format rigmap reads, or builtin:performance), bound to "
                  "the rig's parameters by channel name")
      ->required();
  cmd->add_option("-o,--output", options->output, "Output .glb (binary) or .gltf (JSON)")
      ->required();
  cmd->add_option("--data-root", options->data_root, kDataRootOptionHelp);
  cmd->callback([options, &global]() { run_export(*options, global); });
}

}  // namespace cli
