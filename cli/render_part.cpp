#include "render_part.h"

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>

#include "executables.h"

namespace cli {

bool runs_in_render_part(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (arg == "--") return false;
    if (!arg.empty() && arg.front() == '-') continue;
    for (size_t k = 0; k < kRenderPartCommandCount; ++k) {
      if (arg == kRenderPartCommands[k].name) return true;
    }
    return false;
  }
  return false;
}

int exec_render_part(char** argv) {
  const std::string path = render_part_executable();
  std::fflush(nullptr);
  execv(path.c_str(), argv);
  std::fprintf(stderr,
               "rigmap: failed: this command runs in rigmap's render part, %s, which cannot be "
               "run: %s (the build target rigmap builds it)\n",
               path.c_str(), std::strerror(errno));
  return 3;
}

void add_render_part_commands(CLI::App& app, const char* adder, char** argv) {
  for (size_t k = 0; k < kRenderPartCommandCount; ++k) {
    const RenderPartCommand& command = kRenderPartCommands[k];
    if (std::strcmp(command.adder, adder) != 0) continue;
    CLI::App* stand_in = app.add_subcommand(command.name, command.description);
    stand_in->group(command.help_group);
    stand_in->set_help_flag();  // its --help is the render part's
    stand_in->prefix_command();
    stand_in->callback([argv] { std::exit(exec_render_part(argv)); });
  }
}

}  // namespace cli
