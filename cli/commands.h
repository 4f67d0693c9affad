#pragma once
// The subcommands of `rigmap`. Each group lives in its own cmd_<group>.cpp and adds its
// subcommands to the app; main.cpp only dispatches and maps errors to exit codes.
//
// Exit codes: 0 done, 1 usage error from CLI11 parsing, 2 bad input (a file, an option value),
// 3 a stage failed (a write failed, a render or encode failed), 4 `rigmap diff` (or a job's
// check) found frames or tracks that differ beyond the thresholds.

#include <CLI/CLI.hpp>
#include <string>

#include "pipeline/global.h"

namespace cli {

// Help texts of the options that several subcommands share.
inline constexpr const char* kRigOptionHelp =
    "Rig: a .rig.json, a folder of OBJs, a .glb/.gltf, builtin:ict-character, builtin:ict-actor, "
    "builtin:actor or builtin:character";
inline constexpr const char* kDataRootOptionHelp =
    "Folder that \"data:\" paths in a rig description refer to (default $RIGMAP_DATA_ROOT, else "
    "../shared/data)";

// The options every subcommand sees, the errors and the data root: the pipeline's
// (pipeline/global.h).
using pipeline::data_root_or_default;
using pipeline::DifferenceFound;
using pipeline::GlobalOptions;
using pipeline::StageError;
using pipeline::UsageError;
// A comparison that found a difference beyond its thresholds (DifferenceFound) exits with this.
constexpr int kExitDifferent = 4;

void add_sequence_commands(CLI::App& app, const GlobalOptions& global);  // info, convert
void add_retarget_commands(CLI::App& app, const GlobalOptions& global);  // retarget
void add_apply_commands(CLI::App& app, const GlobalOptions& global);     // apply, suggest
void add_rig_commands(CLI::App& app, const GlobalOptions& global);       // pose, rig
void add_render_commands(CLI::App& app, const GlobalOptions& global);    // render, compare, sheet
void add_job_commands(CLI::App& app, const GlobalOptions& global);       // demo, run, encode
void add_eval_commands(CLI::App& app, const GlobalOptions& global);      // eval
void add_solve_command(CLI::App& app, const GlobalOptions& global);      // solve
void add_farm_commands(CLI::App& app, const GlobalOptions& global);      // farm slurm, farm shell
void add_diff_commands(CLI::App& app, const GlobalOptions& global);      // diff
void add_export_command(CLI::App& app, const GlobalOptions& global);     // export
void add_timeline_command(CLI::App& app, const GlobalOptions& global);   // timeline
// export-map
void add_export_map_command(CLI::App& app, const GlobalOptions& global);

// `rigmap info FILE` for what is not a sequence (a mesh or a rig): prints its summary; a rig's
// "data:" paths resolve under data_root_or_default(data_root).
// Returns false when the file is not of a kind that rig/ reads.
bool print_mesh_or_rig_info(const std::string& path, const GlobalOptions& global,
                            const std::string& data_root = "");

}  // namespace cli
