// rigmap: facial performance retargeting and headless rendering of review clips.
//
// The light executable: the commands that neither render nor encode run here, linked without the
// render stack; the others (command_groups.h) hand over to the render part, rigmap-render
// (main_render.cpp), by exec with the same argv.
#include "app.h"
#include "base/atomic_file.h"
#include "command_groups.h"
#include "commands.h"
#include "render_part.h"

int main(int argc, char** argv) {
  if (cli::runs_in_render_part(argc, argv)) return cli::exec_render_part(argv);
  // A farm cancelling a task (SIGTERM), Ctrl-C: no temporary file is left behind.
  rigmap::remove_temporaries_on_termination();
  CLI::App app;
  cli::GlobalOptions global;
  cli::configure_app(app, global);
#define RIGMAP_ADD_HERE(adder) cli::adder(app, global);
#define RIGMAP_ADD_STAND_INS(adder) cli::add_render_part_commands(app, #adder, argv);
  RIGMAP_COMMAND_GROUPS(RIGMAP_ADD_HERE, RIGMAP_ADD_STAND_INS)
  return cli::run_app(app, argc, argv);
}
