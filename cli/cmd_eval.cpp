// rigmap subcommands: eval, solve.
#include "commands.h"

namespace cli {

void add_eval_commands(CLI::App& app, const GlobalOptions& global) {
  (void)app;
  (void)global;
}

}  // namespace cli
