// rigmap: facial performance retargeting and headless rendering of review clips.
#include <cstdio>
#include <exception>

#include "base/atomic_file.h"
#include "base/error.h"
#include "commands.h"

int main(int argc, char** argv) {
  // A farm cancelling a task (SIGTERM), Ctrl-C: no temporary file is left behind.
  rigmap::remove_temporaries_on_termination();
  CLI::App app{
      "rigmap: learn a mapping from an actor's tracked expression coefficients (ARKit / Live Link "
      "Face, any CSV) to a character's rig parameters from a few posed example frames and all the "
      "unlabelled frames, write the parameters (CSV, Maya .anim), and render review clips "
      "offscreen.\n\nExit codes: 0 done, 1 bad command line, 2 bad input, 3 a stage failed, 4 "
      "`diff` (or a job's check) found a difference beyond its thresholds.",
      "rigmap"};
  app.set_version_flag("--version", std::string("rigmap ") + RIGMAP_VERSION);
  app.require_subcommand(1);
  app.fallthrough();  // -q and -v work after the subcommand too
  cli::GlobalOptions global;
  app.add_flag("-q,--quiet", global.quiet, "Print errors only")->configurable(false);
  app.add_flag("-v,--verbose", global.verbose, "Print more detail");

  cli::add_sequence_commands(app, global);
  cli::add_retarget_commands(app, global);
  cli::add_apply_commands(app, global);
  cli::add_rig_commands(app, global);
  cli::add_render_commands(app, global);
  cli::add_job_commands(app, global);
  cli::add_eval_commands(app, global);
  cli::add_solve_command(app, global);
  cli::add_farm_commands(app, global);
  cli::add_diff_commands(app, global);
  cli::add_export_command(app, global);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 1;
  } catch (const rigmap::InputError& e) {
    std::fprintf(stderr, "rigmap: error: %s\n", e.what());
    return 2;
  } catch (const cli::DifferenceFound& e) {
    std::fprintf(stderr, "rigmap: differs: %s\n", e.what());
    return cli::kExitDifferent;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rigmap: failed: %s\n", e.what());
    return 3;
  }
  return 0;
}
