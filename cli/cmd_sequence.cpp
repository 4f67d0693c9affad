// rigmap subcommands: info, convert.
#include "commands.h"

namespace cli {

void add_sequence_commands(CLI::App& app, const GlobalOptions& global) {
  (void)app;
  (void)global;
}

}  // namespace cli
