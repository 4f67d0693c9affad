#include "app.h"

#include <cstdio>
#include <exception>
#include <string>

#include "base/error.h"
#include "progress.h"

namespace cli {

void configure_app(CLI::App& app, GlobalOptions& global) {
  app.name("rigmap");
  app.description(
      "rigmap: learn a mapping from an actor's tracked expression coefficients (ARKit / Live Link "
      "Face, any CSV) to a character's rig parameters from a few posed example frames and all the "
      "unlabelled frames, write the parameters (CSV, Maya .anim), and render review clips "
      "offscreen.\n\nExit codes: 0 done, 1 bad command line, 2 bad input, 3 a stage failed, 4 "
      "`diff` (or a job's check) found a difference beyond its thresholds.");
  app.set_version_flag("--version", std::string("rigmap ") + RIGMAP_VERSION);
  app.require_subcommand(1);
  app.fallthrough();                       // -q and -v work after the subcommand too
  global.reporter = &terminal_reporter();  // the pipeline's lines and progress
  app.add_flag("-q,--quiet", global.quiet, "Print errors only")->configurable(false);
  app.add_flag("-v,--verbose", global.verbose, "Print more detail");
}

int run_app(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 1;
  } catch (const rigmap::InputError& e) {
    std::fprintf(stderr, "rigmap: error: %s\n", e.what());
    return 2;
  } catch (const DifferenceFound& e) {
    std::fprintf(stderr, "rigmap: differs: %s\n", e.what());
    return kExitDifferent;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rigmap: failed: %s\n", e.what());
    return 3;
  }
  return 0;
}

}  // namespace cli
