// rigmap timeline: several jobs' review clips as one OpenTimelineIO timeline (pipeline/
// otio_timeline.h).
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "commands.h"
#include "pipeline/otio_timeline.h"

namespace cli {

namespace {

struct TimelineOptions {
  std::vector<std::string> dirs;
  std::string output;
  std::string name;
};

void run_timeline(const TimelineOptions& options, const GlobalOptions& global) {
  const std::vector<pipeline::ReviewSidecar> shots =
      pipeline::write_otio_timeline(options.dirs, options.output, options.name);
  if (global.quiet) return;
  for (const pipeline::ReviewSidecar& shot : shots) {
    std::printf("  %-16s %-8s %6lld frames at %g fps  %s\n", shot.shot.c_str(),
                shot.version.c_str(), static_cast<long long>(shot.frame_count), shot.fps,
                shot.movie.c_str());
  }
  std::printf("wrote %s (%zu shot%s)\n", options.output.c_str(), shots.size(),
              shots.size() == 1 ? "" : "s");
}

}  // namespace

void add_timeline_command(CLI::App& app, const GlobalOptions& global) {
  auto options = std::make_shared<TimelineOptions>();
  CLI::App* cmd = app.add_subcommand(
      "timeline",
      "Write an OpenTimelineIO timeline (.otio) of several jobs' review clips, one clip per "
      "shot in shot order, from each output folder's review.json");
  cmd->add_option("outputs", options->dirs, "Job output folders (or their review.json files)")
      ->required();
  cmd->add_option("-o,--output", options->output, "Output .otio")->required();
  cmd->add_option("--name", options->name, "The timeline's name (default: the output's name)");
  cmd->callback([options, &global]() { run_timeline(*options, global); });
}

}  // namespace cli
