// rigmap subcommands: retarget, apply, suggest.
#include "commands.h"

namespace cli {

void add_retarget_commands(CLI::App& app, const GlobalOptions& global) {
  (void)app;
  (void)global;
}

}  // namespace cli
