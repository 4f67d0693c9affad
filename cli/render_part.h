#pragma once
// The light `rigmap` executable's view of the commands that run in the render part
// (cli/executables.h): their names and help lines, so that `rigmap --help` lists every command,
// and the hand-over, which execs the render part with the same argv (the same process, so the
// same pid, signals, output and exit code). Compiled into the light executable only.
//
// The table is generated at build time by the render part itself (`rigmap-render
// --write-command-table FILE`, cli/main_render.cpp) from the commands it defines, so the help
// lines cannot drift from the commands.

#include <cstddef>

namespace CLI {
class App;
}

namespace cli {

struct RenderPartCommand {
  const char* adder;        // the cli:: function that adds it (command_groups.h)
  const char* name;         // "render"
  const char* description;  // its line in `rigmap --help`
  const char* help_group;   // the heading it is listed under ("Subcommands")
};
extern const RenderPartCommand kRenderPartCommands[];
extern const size_t kRenderPartCommandCount;

// Whether argv names a render-part command: its first argument that is not an option (the
// top-level options -q, -v, --help and --version take no value), before any "--".
bool runs_in_render_part(int argc, char** argv);

// Replaces this process by the render part with `argv`. Returns only when that fails, having
// said why on stderr: exit code 3.
int exec_render_part(char** argv);

// Adds the render-part commands that `adder` adds to `app`, as stand-ins: the same names, help
// lines and headings; parsing one hands `argv` over to the render part.
void add_render_part_commands(CLI::App& app, const char* adder, char** argv);

}  // namespace cli
