#include "pipeline/render_options.h"

#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "pipeline/report.h"
#include "render/audio.h"
#include "render/camera.h"
#include "render/clip.h"
#include "render/clip_outputs.h"
#include "render/timeline.h"
#include "rig/sequence_source.h"
#include "sequence/sequence_io.h"

namespace pipeline {

namespace {

std::pair<int, int> parse_size(const std::string& text) {
  int width = 0, height = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &width, &x, &height, &extra) != 3 ||
      (x != 'x' && x != 'X') || width < 2 || height < 2 || width > 8192 || height > 8192) {
    throw UsageError("--size '" + text + "': expected WxH, e.g. 512x512 (2..8192)");
  }
  return {width, height};
}

}  // namespace

LookOptions look_options(const ViewOptions& view) {
  LookOptions look;
  const auto size = parse_size(view.size);
  look.width = size.first;
  look.height = size.second;
  try {
    look.view = render::parse_view_preset(view.view);
  } catch (const rigmap::InputError& e) {
    throw UsageError(std::string("--view: ") + e.what());
  }
  try {
    look.style = render::parse_look_style(view.look);
  } catch (const rigmap::InputError& e) {
    throw UsageError(std::string("--look: ") + e.what());
  }
  look.orthographic = view.orthographic;
  look.wireframe = view.wireframe;
  return look;
}

render::ClipOptions clip_options(const ViewOptions& view) {
  return clip_options(look_options(view));
}

render::GlBackend gl_backend(const std::string& name) {
  try {
    return render::parse_gl_backend(name);
  } catch (const rigmap::InputError& e) {
    throw UsageError(std::string("--gl: ") + e.what());
  }
}

std::string output_shot(const OutputOptions& output) {
  return std::filesystem::path(output.out_dir).lexically_normal().filename().string();
}

render::ClipOutputOptions clip_output_options(const OutputOptions& output, double fps, int every) {
  render::ClipOutputOptions options;
  if (!output.no_frames) options.frames_directory = output.out_dir;
  options.write.png_compression = output.png_compression;
  options.video = output.video;
  options.video_fps = fps / every;
  options.codec = output.codec;
  options.crf = output.crf;
  options.preset = output.preset;
  return options;
}

void add_clip_audio(render::ClipOutputOptions& options, const OutputOptions& output,
                    const render::ClipTimeline& take, const std::vector<int>& rows,
                    const std::string& source_video) {
  if (options.video.empty() && !output.audio.empty()) throw UsageError("--audio: give --video too");
  if (options.video.empty() || rows.empty()) return;
  options.timecode = render::row_timecode(take, rows.front(), options.video_fps);
  render::AudioPlacement placement;
  placement.path = output.audio;
  placement.what = "--audio";
  if (placement.path.empty() && !source_video.empty() &&
      render::audio_problem(source_video).empty()) {
    placement.path = source_video;
    placement.what = "--source (its audio)";
  }
  const bool has_offset = output.audio_offset != OutputOptions::kNoAudioOffset;
  if (placement.path.empty()) {
    if (has_offset) throw UsageError("--audio-offset: give --audio too");
    return;
  }
  placement.has_offset = has_offset;
  placement.offset = has_offset ? output.audio_offset : 0.0;
  const double seconds = static_cast<double>(rows.size()) / options.video_fps;
  options.audio_start = render::align_audio(placement, take, rows.front(), seconds);
  options.audio = placement.path;
}

render::ClipOutputOptions clip_files(const OutputOptions& output, const render::ClipTimeline& take,
                                     const std::vector<int>& rows, int every,
                                     const std::string& source_video) {
  render::ClipOutputOptions files = clip_output_options(output, take.fps, every);
  add_clip_audio(files, output, take, rows, source_video);
  return files;
}

std::vector<std::string> occlusion_lines(const render::ClipStats& stats, bool verbose) {
  const int rigs = stats.occlusion_baked + stats.occlusion_reused;
  if (rigs == 0) return {};
  char line[256];
  if (verbose) {
    std::snprintf(line, sizeof line,
                  "render: occlusion of %d rig%s: %d baked, %d from the cache or memory, %.2f s",
                  rigs, rigs == 1 ? "" : "s", stats.occlusion_baked, stats.occlusion_reused,
                  stats.occlusion_seconds);
    return {line};
  }
  if (stats.occlusion_baked == 0 || stats.occlusion_seconds < 1.0) return {};
  std::snprintf(line, sizeof line, "render: baking the occlusion took %.1f s%s",
                stats.occlusion_seconds,
                stats.occlusion_cache_folder
                    ? ""
                    : " (set RIGMAP_CACHE_DIR to a folder to keep it for the next run)");
  return {line};
}

render::ClipStats write_clip(render::ClipRenderer& clip, const std::vector<int>& rows,
                             const render::ClipOutputOptions& files, bool slate,
                             const std::function<void(int64_t, int64_t)>& progress) {
  render::ClipOutputOptions with_lead_in = files;
  with_lead_in.lead_in_frames = slate ? 1 : 0;
  const render::ClipOutputs outputs =
      render::make_clip_outputs(with_lead_in, clip.width(), clip.height());
  render::ClipRun run;
  run.rows = rows;
  outputs.attach(run);
  const render::Image lead_in = slate ? clip.slate() : render::Image();
  if (slate) run.lead_in = &lead_in;
  run.progress = progress;
  return clip.run(run);
}

DrivenRig load_driven(const std::string& rig_spec, const std::string& params_path,
                      const ViewOptions& view, const GlobalOptions& global) {
  DrivenRig driven;
  rig::LoadOptions load;
  load.data_root = data_root_or_default(view.data_root);
  driven.rig = std::make_unique<rig::Rig>(rig::load_rig(rig_spec, load));
  driven.track = rig::load_sequence(params_path);
  driven.bound = rig::bind_track(driven.track, *driven.rig, params_path);
  if (global.verbose)
    say(global, "rigmap: " + params_path + " " + driven.bound.summary(*driven.rig));
  return driven;
}

PanelSpec parse_panel(const std::string& text) {
  // "caption=RIG:PARAMS"; RIG may itself hold ':' (builtin:character), so split at the last ':'.
  const size_t eq = text.find('=');
  const size_t colon = text.rfind(':');
  if (eq == std::string::npos || colon == std::string::npos || colon < eq || eq == 0 ||
      colon == eq + 1 || colon + 1 == text.size()) {
    throw UsageError("--panel '" + text +
                     "': expected caption=RIG:PARAMS, e.g. "
                     "\"rls=builtin:character:rls.csv\"");
  }
  return {text.substr(0, eq), text.substr(eq + 1, colon - eq - 1), text.substr(colon + 1)};
}

}  // namespace pipeline
