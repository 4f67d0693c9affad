#pragma once
// The options `render`, `compare` and `sheet` share: how panels look (size, view, GL back end)
// and where a clip goes (frames, video), and loading a rig with the track that drives it.

#include <memory>
#include <string>
#include <vector>

#include "pipeline/global.h"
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
  // --slate (the video's first frame), --burnins (text in the frames' corners), --shot NAME.
  bool slate = false, burnins = false;
  std::string shot;
};

// Panel size, camera and look of --size, --view, --ortho, --wireframe (UsageError when bad).
render::ClipOptions clip_options(const ViewOptions& view);
// --gl; UsageError naming the option when bad.
render::GlBackend gl_backend(const std::string& name);
// --slate and --burnins into `options`, as a job's render.slate and render.burnins (true) would:
// the shot --shot (default the output folder's name), the methods `captions`.
void apply_review_flags(const OutputOptions& output, const std::string& source,
                        const std::vector<std::string>& captions, render::ClipOptions& options);
// Frames into -o (unless --no-frames) and --video at the track's rate divided by --every (so
// that the video keeps real time).
render::ClipOutputOptions clip_output_options(const OutputOptions& output, double fps, int every);
// The video's sound and timecode: --audio (else the audio track of `source_video`, when it has
// one) placed by --audio-offset or the timecodes (render::align_audio) from the first of `rows`,
// and that row's timecode (render::row_timecode).
void add_clip_audio(render::ClipOutputOptions& options, const OutputOptions& output,
                    const render::ClipTimeline& take, const std::vector<int>& rows,
                    const std::string& source_video);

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
// A clip panel showing `driven`'s rig posed by its track (blank at frames the track lacks).
render::ClipPanel rig_panel(const std::string& caption, const DrivenRig& driven);
// `leading` then `methods`; with a truth, the truth beside the methods and each method's error
// view under it (render::truth_error_panels) on the scale `error_max_mm` (0: automatic; below 0:
// UsageError naming `option`).
std::vector<render::ClipPanel> method_panels(std::vector<render::ClipPanel> leading,
                                             std::vector<render::ClipPanel> methods,
                                             const render::ClipPanel* truth, double error_max_mm,
                                             const std::string& option,
                                             render::ClipOptions& options);

}  // namespace pipeline
