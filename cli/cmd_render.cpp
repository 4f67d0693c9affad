// rigmap subcommands: render, compare, sheet.
#include "commands.h"

namespace cli {

void add_render_commands(CLI::App& app, const GlobalOptions& global) {
  (void)app;
  (void)global;
}

}  // namespace cli
