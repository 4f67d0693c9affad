#include "pipeline/render_options.h"

#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "pipeline/report.h"
#include "pipeline/stages.h"
#include "render/audio.h"
#include "render/camera.h"
#include "render/clip.h"
#include "render/clip_outputs.h"
#include "render/review.h"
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

void apply_review_flags(const OutputOptions& output, const std::string& source,
                        const std::vector<std::string>& captions, render::ClipOptions& options) {
  if (!output.slate && !output.burnins) return;
  JobSpec job;
  job.review.slate = output.slate;
  job.review.burnins = output.burnins;
  job.review.shot =
      output.shot.empty()
          ? std::filesystem::path(output.out_dir).lexically_normal().filename().string()
          : output.shot;
  job.source = source;
  for (const std::string& caption : captions) job.methods.push_back({caption, caption, {}});
  apply_review(job, options);
}

render::ClipOptions clip_options(const ViewOptions& view) {
  render::ClipOptions options;
  const auto size = parse_size(view.size);
  options.panel_width = size.first;
  options.panel_height = size.second;
  try {
    options.camera.view = render::parse_view_preset(view.view);
  } catch (const rigmap::InputError& e) {
    throw UsageError(std::string("--view: ") + e.what());
  }
  options.camera.perspective = !view.orthographic;
  options.look.wireframe = view.wireframe;
  return options;
}

render::GlBackend gl_backend(const std::string& name) {
  try {
    return render::parse_gl_backend(name);
  } catch (const rigmap::InputError& e) {
    throw UsageError(std::string("--gl: ") + e.what());
  }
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

render::ClipPanel rig_panel(const std::string& caption, const DrivenRig& driven) {
  render::ClipPanel panel;
  panel.caption = caption;
  panel.rig = driven.rig.get();
  panel.parameters = driven.bound.parameters;
  panel.frames = driven.track.frames;
  return panel;
}

std::vector<render::ClipPanel> method_panels(std::vector<render::ClipPanel> leading,
                                             std::vector<render::ClipPanel> methods,
                                             const render::ClipPanel* truth, double error_max_mm,
                                             const std::string& option,
                                             render::ClipOptions& options) {
  if (!truth) {
    for (auto& panel : methods) leading.push_back(std::move(panel));
    return leading;
  }
  if (!(error_max_mm >= 0.0)) throw UsageError(option + ": expected >= 0 (0: automatic)");
  options.error.max_mm = error_max_mm;
  return render::truth_error_panels(std::move(leading), *truth, std::move(methods), options);
}

}  // namespace pipeline
