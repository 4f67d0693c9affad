#pragma once
// The groups of `rigmap` subcommands in the order `rigmap --help` lists them, each marked as
// light (it neither renders nor encodes, so the `rigmap` executable links it and starts without
// the render stack) or render (it runs in the render part, cli/main_render.cpp, which `rigmap`
// execs for it). One list for both executables and the table of render-part commands that the
// light one shows in its help (cli/render_part.h).
//
// RIGMAP_COMMAND_GROUPS(LIGHT, RENDER) expands LIGHT(f) or RENDER(f) for each cli::f that adds a
// group (commands.h).
#define RIGMAP_COMMAND_GROUPS(LIGHT, RENDER) \
  LIGHT(add_sequence_commands)               \
  LIGHT(add_retarget_commands)               \
  LIGHT(add_apply_commands)                  \
  LIGHT(add_rig_commands)                    \
  RENDER(add_render_commands)                \
  RENDER(add_job_commands)                   \
  RENDER(add_eval_commands)                  \
  LIGHT(add_solve_command)                   \
  RENDER(add_farm_commands)                  \
  LIGHT(add_timeline_command)                \
  RENDER(add_diff_commands)                  \
  LIGHT(add_export_command)                  \
  LIGHT(add_export_map_command)
