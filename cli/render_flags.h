#pragma once
// The flags that `render`, `compare` and `sheet` share, into pipeline/render_options.h's types.

#include <CLI/CLI.hpp>

#include "commands.h"
#include "pipeline/render_options.h"

namespace cli {

using pipeline::OutputOptions;
using pipeline::ViewOptions;

void add_view_flags(CLI::App* cmd, ViewOptions& view);
void add_output_flags(CLI::App* cmd, OutputOptions& output);

// The sheet subcommand (cmd_sheet.cpp); add_render_commands adds it after compare.
void add_sheet_command(CLI::App& app, const GlobalOptions& global);

}  // namespace cli
