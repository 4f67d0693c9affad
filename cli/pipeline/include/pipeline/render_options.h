#pragma once
// The options `render`, `compare` and `sheet` share as their flags give them (--size WxH, --view,
// ...), parsed into the pipeline's typed options (pipeline/comparison.h: LookOptions); where a
// clip goes (frames, video, sound, the review options) and writing it; loading a rig with the
// track that drives it.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "pipeline/comparison.h"
#include "pipeline/global.h"
#include "pipeline/review_options.h"
#include "render/clip.h"
#include "render/clip_outputs.h"
#include "render/gl_context.h"
#include "render/timeline.h"
#include "rig/bind.h"
#include "rig/rig.h"
#include "sequence/sequence.h"

namespace pipeline {

struct ViewOptions {
  std::string size = "512x512";
  std::string view = "front";
  std::string look = render::look_style_name(render::kDefaultLookStyle);  // --look: studio or flat
  std::string gl = "osmesa";
  bool orthographic = false;
  bool wireframe = false;
  std::string data_root;
};

struct OutputOptions {
  std::string out_dir;
  std::string video;
  int png_compression = 1;
  std::string codec = "h264";  // --codec: h264 or prores (render::VideoOptions::codec)
  int crf = 18;
  std::string preset = "veryfast";
  bool no_frames = false;
  std::string audio;                                // --audio: the performance's sound in the video
  double audio_offset = kNoAudioOffset;             // --audio-offset: seconds from the take's start
  static constexpr double kNoAudioOffset = -1e300;  // not given: align by timecode
  // --slate (the video's first frame), --burnins (text in the frames' corners), --shot NAME
  // (default: the output folder's name, output_shot).
  ReviewOptions review;
};

// --size WxH, --view, --look, --ortho, --wireframe as typed options (UsageError naming the flag
// when bad).
LookOptions look_options(const ViewOptions& view);
// The clip options of look_options(view).
render::ClipOptions clip_options(const ViewOptions& view);
// --gl; UsageError naming the option when bad.
render::GlBackend gl_backend(const std::string& name);
// The shot a command's slate and burn-ins name without --shot: the output folder's name.
std::string output_shot(const OutputOptions& output);
// Frames into -o (unless --no-frames) and --video at the track's rate divided by `every` (so
// that the video keeps real time).
render::ClipOutputOptions clip_output_options(const OutputOptions& output, double fps, int every);
// The video's sound and timecode: --audio (else the audio track of `source_video`, when it has
// one) placed by --audio-offset or the timecodes (render::align_audio) from the first of `rows`,
// and that row's timecode (render::row_timecode).
void add_clip_audio(render::ClipOutputOptions& options, const OutputOptions& output,
                    const render::ClipTimeline& take, const std::vector<int>& rows,
                    const std::string& source_video);
// Both: the files of a clip of `rows` (every `every`th frame of `take`), checked before any
// rendering.
render::ClipOutputOptions clip_files(const OutputOptions& output, const render::ClipTimeline& take,
                                     const std::vector<int>& rows, int every,
                                     const std::string& source_video = "");
// Renders `rows` of `clip` into `files`, headed by the slate when `slate` (the video's first
// frame); progress(done, total) as frames complete.
// What getting the studio look's occlusion cost (render::ClipStats): with `verbose` always
// ("render: occlusion of 2 rigs: 1 baked, 1 from the cache or memory, 0.21 s"), else only a bake of
// a second or more, with the hint to keep it in RIGMAP_CACHE_DIR when that is not set.
std::vector<std::string> occlusion_lines(const render::ClipStats& stats, bool verbose);

render::ClipStats write_clip(render::ClipRenderer& clip, const std::vector<int>& rows,
                             const render::ClipOutputOptions& files, bool slate,
                             const std::function<void(int64_t, int64_t)>& progress);

// A rig and the track that drives it (rig::bind_track).
struct DrivenRig {
  std::unique_ptr<rig::Rig> rig;
  retarget::Sequence track;
  rig::BoundTrack bound;
};
DrivenRig load_driven(const std::string& rig_spec, const std::string& params_path,
                      const ViewOptions& view, const GlobalOptions& global);

// "caption=RIG:PARAMS" of --panel (RIG may hold ':', as builtin:character does).
struct PanelSpec {
  std::string caption, rig, params;
};
PanelSpec parse_panel(const std::string& text);

}  // namespace pipeline
