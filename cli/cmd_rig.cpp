// rigmap subcommands: pose, rig.
#include "commands.h"

namespace cli {

void add_rig_commands(CLI::App& app, const GlobalOptions& global) {
  (void)app;
  (void)global;
}

}  // namespace cli

namespace cli {
bool print_mesh_or_rig_info(const std::string& path, const GlobalOptions& global) {
  (void)path;
  (void)global;
  return false;
}
}  // namespace cli
