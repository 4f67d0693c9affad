// rigmap subcommands: demo, run, encode.
#include "commands.h"

namespace cli {

void add_job_commands(CLI::App& app, const GlobalOptions& global) {
  (void)app;
  (void)global;
}

}  // namespace cli
