#pragma once
// The clip renderer: every rendered clip of rigmap (`render`, `compare`, `sheet` and the render
// stage of `run`) is panels over a timeline, streamed one frame at a time through
//
//   evaluate each rig panel -> draw -> read back -> compose the panels -> the sinks
//
// A panel shows a rig posed by a parameter matrix (rig::bind_track), a video, a numbered image
// sequence, or nothing. Frames are composed with captions, frame number and timecode and an
// optional curve strip (render/compositor.h), or, for a single panel, are the panel's own image.
// Around it: the timeline (render/timeline.h), what a source path is (render/clip_source.h),
// the truth / error-view layout, guess marks and curves of a review (render/review.h), its files
// (render/clip_outputs.h) and the contact sheet (render/contact_sheet.h).
// The loop reuses its panel images, the composed frame and the parameter rows (only a resumed
// run builds each frame's file name), and the sinks hold a few frames at most, never the clip.
//
//   render::ClipRenderer clip(gl, panels, render::timeline_of(track), options);
//   render::ClipRun run;
//   run.rows = rows;
//   run.sinks = {frames.get(), video.get()};
//   const render::ClipStats stats = clip.run(run);

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "render/camera.h"
#include "render/compositor.h"
#include "render/contact_sheet.h"
#include "render/frame_sink.h"
#include "render/gl_context.h"
#include "render/image.h"
#include "render/look.h"
#include "render/timeline.h"
#include "rig/rig.h"

namespace render {

struct ClipPanel {
  std::string caption;
  // A rig posed by `parameters` (#rows x #P, the rig's parameter order). The rig must outlive the
  // ClipRenderer; panels of one rig share its renderer.
  const rig::Rig* rig = nullptr;
  Eigen::MatrixXd parameters;
  // The frame number of each parameter row; when set, a timeline frame the track lacks leaves
  // the panel blank. Empty: parameter row i is timeline row i.
  std::vector<int64_t> frames;
  // Or a video (anything FFmpeg reads): timeline row i shows the video's frame i, blank past its
  // end.
  std::string video;
  // Or numbered images (DIR/frame_%05d.png) holding the timeline's frame numbers; a missing image
  // leaves the panel blank.
  std::string image_pattern;
  // Or an error view: the mesh of rig panel `error_of` coloured by each vertex's distance to the
  // same vertex of rig panel `error_against` (the truth; the same vertex count), in mm on the
  // clip's one scale (ClipOptions::error) through render::error_color, with a legend bar at the
  // bottom. Both panels come before this one; blank at a frame where either is.
  int error_of = -1, error_against = -1;
  // A mapping's result (a method, its error view): marked on the frames where the mapping
  // guesses (ClipOptions::extrapolation over 1). The source and the truth are not.
  bool guesses = false;
  // None of them: a blank panel.
};

struct ClipOptions {
  int panel_width = 512;
  int panel_height = 512;
  CameraOptions camera;  // every rig panel's camera frames its rig's neutral
  Look look;
  // Where the studio look keeps each rig's baked occlusion (render/occlusion.h); empty: the rig
  // cache's folder (RIGMAP_CACHE_DIR), or none.
  std::string occlusion_cache_dir;
  // Compose the panels with captions, frame label and curves. false: exactly one panel, and a
  // frame is its image (panel_width x panel_height).
  bool compose = true;
  // Panels per row: 0 one row; kBalancedColumns two rows when more than five panels.
  int columns = 0;
  static constexpr int kBalancedColumns = -1;
  CurveSet curves;  // the strip under the panels (none when empty)
  // true: the curves hold one value per frame of the run (the cursor is the frame's place in the
  // run); false: one value per timeline row.
  bool curves_over_run = false;
  // The extrapolation flag of each timeline row (retarget::extrapolation; empty: unknown). Where it
  // is over 1 the composed frame marks the panels that guess (mark_guessing fills it).
  std::vector<double> extrapolation;
  // Burn-ins over every frame (composed or a single panel's; render/compositor.h); none when
  // empty.
  Burnins burnins;
  // The slate (ClipRenderer::slate): a card of the frame's size before the first frame.
  SlateOptions slate;
  // The error views' scale, the same for every panel and frame of the clip.
  struct ErrorScale {
    double unit_mm = 10.0;  // millimetres per mesh unit (ICT-FaceKit and the built-in faces: cm)
    // The top of the colour scale in mm (farther vertices take its top colour); 0: nice_scale
    // (render/colormap.h) of the largest 99th percentile of an error view's vertex distances
    // over the timeline (every row, or 240 spread evenly over it: the same scale for every run
    // and shard of the clip), so that a few stray vertices do not wash out the face.
    double max_mm = 0.0;
    // Behind the face and legend of an error view: a mid grey that both ends of the colour map
    // stand out from (the clip's dark background would hide the dark end), with dark text.
    Color background{0.50f, 0.50f, 0.52f};
    Color text{0.05f, 0.05f, 0.06f};
  } error;
};

// What one run of a clip renders and where it goes.
struct ClipRun {
  std::vector<int> rows;  // timeline rows, in order
  // Written to `sinks` (not new_frames or the sheet) before the first row, numbered the first
  // row's frame - 1: a slate at the head of the video. Null: none.
  const Image* lead_in = nullptr;
  std::vector<FrameSink*> sinks;      // every frame of the run (kept ones too)
  FrameSink* new_frames = nullptr;    // only the frames this run renders
  ContactSheetSink* sheet = nullptr;  // the frames it wants (kept ones too)
  // Resume: a frame whose file (directory / format_frame_name(pattern, frame)) exists is kept,
  // not rendered; it is read back only when a sink needs it. Empty directory: render every frame.
  std::string keep_directory, keep_pattern;
  std::function<void(int64_t done, int64_t total)> progress;
};

struct ClipStats {
  int64_t rendered = 0, kept = 0;
  double evaluate_seconds = 0, draw_seconds = 0, compose_seconds = 0;
  // The studio look's occlusion, got when the renderer was made (render/occlusion.h): rigs baked,
  // rigs read from the cache folder or from this process's memory, the seconds both took, and
  // whether a cache folder kept them (ClipOptions::occlusion_cache_dir or RIGMAP_CACHE_DIR).
  int occlusion_baked = 0, occlusion_reused = 0;
  double occlusion_seconds = 0;
  bool occlusion_cache_folder = false;
};

class ClipRenderer {
 public:
  // `gl` must outlive the renderer. Throws std::invalid_argument for no panels (or not one panel
  // without compose), a parameter matrix of the wrong width or height; rig::InputError for a
  // video that cannot be opened.
  ClipRenderer(const GlContext& gl, std::vector<ClipPanel> panels, ClipTimeline timeline,
               const ClipOptions& options);
  ~ClipRenderer();
  ClipRenderer(const ClipRenderer&) = delete;
  ClipRenderer& operator=(const ClipRenderer&) = delete;

  int width() const;  // of a frame
  int height() const;
  const ClipTimeline& timeline() const;
  // The top of the error views' colour scale in mm (ClipOptions::error; 0 without error views).
  double error_scale_mm() const;

  // The slate (ClipOptions::slate) at the frame's size.
  Image slate() const;

  // The panels of the last frame rendered (each panel's own image, before composing; empty where
  // blank), their captions, and whether a panel shows anything at all (a rig, video, images or
  // an error view; not a blank cell).
  size_t panel_count() const;
  const Image& panel_image(size_t i) const;
  const std::string& panel_caption(size_t i) const;
  bool panel_shows(size_t i) const;

  // Renders timeline row `row` (`run_index`: its place in the run, for the curve cursor); the
  // image is owned by the renderer and overwritten by the next call.
  const Image& render_frame(int row, int run_index);
  // Renders run.rows through the sinks and finishes them (new_frames, sinks, sheet).
  ClipStats run(const ClipRun& run);

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace render
