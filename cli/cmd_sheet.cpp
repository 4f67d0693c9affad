// rigmap sheet: chosen frames of a rig driven by a track, tiled into one contact sheet through the
// clip renderer (render/clip.h, render::ContactSheetSink of render/contact_sheet.h).
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "commands.h"
#include "render/clip.h"
#include "render/contact_sheet.h"
#include "render/timeline.h"
#include "render_flags.h"

namespace cli {

using pipeline::clip_options;
using pipeline::DrivenRig;
using pipeline::gl_backend;
using pipeline::load_driven;

namespace {
// ---- sheet ----

struct SheetCommand {
  std::string rig, params, output, at, title;
  int count = 8, columns = 4;
  ViewOptions view;
};

// The rows of --at 0,10,20 (frame numbers, repeats kept), or --count rows spread over the track.
std::vector<int> sheet_rows(const SheetCommand& command, const retarget::Sequence& track) {
  std::vector<int> rows;
  if (command.at.empty()) {
    std::vector<int> all(static_cast<size_t>(track.num_frames()));
    for (size_t r = 0; r < all.size(); ++r) all[r] = static_cast<int>(r);
    return render::spread_rows(all, std::max(1, command.count));
  }
  size_t start = 0;
  while (start <= command.at.size()) {
    const size_t end = std::min(command.at.find(',', start), command.at.size());
    const std::string item = command.at.substr(start, end - start);
    char* stop = nullptr;
    const long long frame = std::strtoll(item.c_str(), &stop, 10);
    if (item.empty() || *stop != '\0') {
      throw UsageError("--at '" + command.at + "': expected frames like 0,10,20");
    }
    const int row = track.row_of_frame(frame);
    if (row < 0) throw UsageError("--at: " + command.params + " has no frame " + item);
    rows.push_back(row);
    start = end + 1;
  }
  return rows;
}

void run_sheet(const SheetCommand& command, const GlobalOptions& global) {
  render::ClipOptions options = clip_options(command.view);
  options.compose = false;
  const DrivenRig driven = load_driven(command.rig, command.params, command.view, global);
  render::ClipRun run;
  run.rows = sheet_rows(command, driven.track);
  const render::GlContext gl(gl_backend(command.view.gl));
  std::vector<render::ClipPanel> panels(1);
  panels[0].rig = driven.rig.get();
  panels[0].parameters = driven.bound.parameters;
  render::ClipRenderer clip(gl, std::move(panels), render::timeline_of(driven.track), options);
  render::ContactSheetOptions layout;
  layout.columns = command.columns;
  layout.title = command.title;
  render::ContactSheetSink sheet(command.output, {}, layout);
  run.sheet = &sheet;
  clip.run(run);
  if (!global.quiet) {
    std::fprintf(stderr, "rigmap: wrote %s (%zu frames)\n", command.output.c_str(),
                 run.rows.size());
  }
}

}  // namespace

void add_sheet_command(CLI::App& app, const GlobalOptions& global) {
  {
    auto command = std::make_shared<SheetCommand>();
    command->view.size = "256x256";
    CLI::App* cmd =
        app.add_subcommand("sheet", "A contact sheet: chosen frames tiled in one PNG (or PDF)");
    cmd->add_option("--rig", command->rig, "Rig")->required();
    cmd->add_option("--params", command->params, "Parameter track")->required();
    cmd->add_option("-o,--output", command->output,
                    "Sheet image (.png, .jpg, .exr), or .pdf (captions as text)")
        ->required();
    cmd->add_option("--at", command->at, "Frames to show, e.g. 0,10,20 (default: --count spread)");
    cmd->add_option("--count", command->count, "Frames spread evenly over the track")
        ->capture_default_str();
    cmd->add_option("--columns", command->columns, "Tiles per row")->capture_default_str();
    cmd->add_option("--title", command->title, "Title line");
    add_view_flags(cmd, command->view);
    cmd->callback([command, &global] { run_sheet(*command, global); });
  }
}

}  // namespace cli
