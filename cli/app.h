#pragma once
// The top of the `rigmap` command line, shared by its two executables (cli/main.cpp, the light
// one that users run, and cli/main_render.cpp, the render part it runs for the commands that
// render): the name, the description, --version, -q and -v, and the mapping of errors to exit
// codes. Both build it here, so that their help and their exit codes cannot differ.

#include <CLI/CLI.hpp>

#include "commands.h"

namespace cli {

// Names `app` "rigmap", gives it its description, --version, -q/--quiet and -v/--verbose (into
// `global`, which must outlive the parse) and requires one subcommand.
void configure_app(CLI::App& app, GlobalOptions& global);

// Parses argv and runs the chosen command; returns the exit code: 0 done (or help printed), 1 a
// bad command line, 2 bad input, 3 a stage failed, kExitDifferent a difference found.
int run_app(CLI::App& app, int argc, char** argv);

}  // namespace cli
