#pragma once
// The comparison clip, built in one place for `rigmap compare`, rigmap.Comparison and a job's
// render stage: a typed spec (the methods' panels, the source, a truth, the labelled frames, the
// curves, the frames, the look and the review options) into the clip renderer's panels, options
// and timeline. Each front door only loads its inputs into the spec (flags, kwargs, job keys).

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "pipeline/frame_selection.h"
#include "pipeline/review_options.h"
#include "render/camera.h"
#include "render/clip.h"
#include "render/clip_outputs.h"
#include "render/look.h"
#include "render/timeline.h"
#include "rig/rig.h"
#include "sequence/sequence.h"

namespace pipeline {

// How the panels look: what --size WxH, --view, --ortho, --wireframe, --look (and a job's
// render.size, render.view, render.look, the Python size=, view=, look=) parse into.
struct LookOptions {
  int width = 512, height = 512;  // one panel, 2..8192 pixels a side
  render::ViewPreset view = render::ViewPreset::front;
  render::LookStyle style = render::kDefaultLookStyle;  // the shading (render/look.h)
  bool orthographic = false;
  bool wireframe = false;
  bool balanced_columns = false;  // panels in rows of about equal length (a job's clip)
};
// The clip options of `look`; UsageError for a size out of range.
render::ClipOptions clip_options(const LookOptions& look);

// A rig posed by a track: a method's panel, the source performance or the truth.
struct PosedTrack {
  std::string caption;
  std::shared_ptr<const rig::Rig> rig;
  retarget::Sequence track;
  std::string name;  // the track in messages (its file, "method svr-lle-rbf")
};

struct ComparisonSpec {
  // The methods, one panel each (left to right). The clip's frames are the first's; every other
  // panel's track must hold the same frames.
  std::vector<PosedTrack> panels;

  // The source panel before them: none, a video, numbered images (a folder or a pattern), or a
  // performance on a rig (source_performance; caption "source: " + the rig's name).
  enum class Source { none, video, images, performance } source = Source::none;
  std::string source_media;  // the video or the images (a folder of frame_%05d.png, a pattern)
  PosedTrack source_performance;

  // The true track (rig nullptr: the first panel's, which must have the same vertices): a truth
  // panel beside the methods and each method's error view under it, on one scale (error_max_mm;
  // 0: automatic).
  std::optional<PosedTrack> truth;
  double error_max_mm = 0.0;

  // Where the mapping guesses: the labelled frames (an examples file's frame column), measured
  // over the source performance (retarget::extrapolation) and marked on the methods' panels and
  // the strip. Or, measured already (a job's fit stage), the flag of each timeline row and the
  // labelled frame numbers.
  std::optional<retarget::Sequence> examples;
  std::string examples_name;
  std::vector<double> extrapolation;
  std::vector<int64_t> labelled;

  // The curve strip: the channels `plot` of the first panel's track, or with plot_each_panel
  // every panel's, named "<channel> (<caption>)".
  std::vector<std::string> plot;
  bool plot_each_panel = false;

  // The frames (a range, every Nth) of the first panel's track the clip selects; the strip and
  // the guess marks span them, or with strip_over_timeline every frame of the clip (so that every
  // run and shard of a job's clip draws the same strip).
  FrameSelection selection;
  bool strip_over_timeline = false;

  LookOptions look;
  ReviewOptions review;
  // The slate's and burn-ins' shot (when review.shot is ""), source and character; the methods
  // are the panels' captions.
  ReviewSubject subject;

  // What the messages call each option (the command's flags; a job's keys, Python's kwargs).
  struct Names {
    std::string panel = "--panel", source = "--source", examples = "--examples",
                error_max = "--error-max", plot = "--plot", frames = "--frames";
  } names;
  // Hears each track's binding summary (rig::BoundTrack::summary: the channels that drive
  // nothing): "<name> <summary>". nullptr: none.
  std::function<void(const std::string&)> on_bound;
};

// What the clip renderer takes, and the rigs its panels point to (kept alive here).
struct Comparison {
  std::vector<render::ClipPanel> panels;
  render::ClipOptions options;
  render::ClipTimeline timeline;
  std::vector<int> rows;     // the timeline rows the spec's selection takes, in order
  std::string source_video;  // the source video ("" = none): its sound plays in a video
  std::vector<std::shared_ptr<const rig::Rig>> rigs;
};

// Builds the comparison of `spec`. Throws UsageError (an InputError naming the option) for bad
// input: no panel, panels with other frames, a selection of no frame, labelled frames without a
// source performance, a negative error_max_mm, a plot channel no track has.
Comparison build_comparison(const ComparisonSpec& spec);

// The slate's and burn-ins' fields of `review` about `subject` (shot, version, date, notes,
// source, character, methods, rigmap; {frame} and {timecode} come per frame).
std::vector<std::pair<std::string, std::string>> review_fields(const ReviewOptions& review,
                                                               const ReviewSubject& subject);
// The burn-ins and the slate of `review` (when on) into the clip's options.
void apply_review(const ReviewOptions& review, const ReviewSubject& subject,
                  render::ClipOptions& options);

}  // namespace pipeline
