// The one comparison builder (pipeline/comparison.h): `rigmap compare`, rigmap.Comparison and a
// job's render stage each fill a ComparisonSpec and draw what this makes of it.
#include "pipeline/comparison.h"

#include <algorithm>
#include <utility>

#include "pipeline/global.h"
#include "render/review.h"
#include "retarget/extrapolation.h"
#include "retarget/labelled_frames.h"
#include "rig/bind.h"

namespace pipeline {

namespace {

// A clip panel of `posed`'s rig (default `fallback`) posed by its track, blank at frames the
// track lacks; the binding's summary to spec.on_bound.
render::ClipPanel posed_panel(const std::string& caption, const PosedTrack& posed,
                              const std::shared_ptr<const rig::Rig>& fallback,
                              const ComparisonSpec& spec, Comparison& out) {
  const std::shared_ptr<const rig::Rig> rig = posed.rig ? posed.rig : fallback;
  if (!rig) throw UsageError(caption + ": " + posed.name + " has no rig to pose");
  const rig::BoundTrack bound = rig::bind_track(posed.track, *rig, posed.name);
  if (spec.on_bound) spec.on_bound(posed.name + " " + bound.summary(*rig));
  render::ClipPanel panel;
  panel.caption = caption;
  panel.rig = rig.get();
  panel.parameters = bound.parameters;
  panel.frames = posed.track.frames;
  out.rigs.push_back(rig);
  return panel;
}

// The labelled frames' flag of each timeline row, measured over the source performance (as a
// job's fit stage measures it), into out.options' guess marks over `strip_rows`.
void mark_examples(const ComparisonSpec& spec, const std::vector<int>& strip_rows,
                   Comparison& out) {
  if (spec.source != ComparisonSpec::Source::performance) {
    throw UsageError(spec.names.examples + " needs " + spec.names.source +
                     " to be a track (the flag is over it)");
  }
  const retarget::Sequence& src = spec.source_performance.track;
  const std::vector<int> labelled = retarget::labelled_rows(src, *spec.examples, spec.examples_name,
                                                            spec.source_performance.name);
  const Eigen::VectorXd flag = retarget::extrapolation(src.values, labelled, src.valid);
  std::vector<double> per_row;
  for (int64_t frame : out.timeline.frames) {
    const auto at = std::find(src.frames.begin(), src.frames.end(), frame);
    if (at == src.frames.end()) {
      throw UsageError(spec.names.examples + ": the source " + spec.source_performance.name +
                       " has no frame " + std::to_string(frame) + " (the panels' tracks have)");
    }
    per_row.push_back(flag(at - src.frames.begin()));
  }
  std::vector<int64_t> labelled_frames;
  for (int r : labelled) labelled_frames.push_back(src.frames[static_cast<size_t>(r)]);
  render::mark_guessing(out.timeline, std::move(per_row), labelled_frames, strip_rows, out.options);
}

}  // namespace

render::ClipOptions clip_options(const LookOptions& look) {
  if (look.width < 2 || look.height < 2 || look.width > 8192 || look.height > 8192) {
    throw UsageError("size " + std::to_string(look.width) + "x" + std::to_string(look.height) +
                     ": expected 2..8192 pixels a side");
  }
  render::ClipOptions options;
  options.panel_width = look.width;
  options.panel_height = look.height;
  options.camera.view = look.view;
  options.camera.perspective = !look.orthographic;
  options.look = render::look_of(look.style);
  options.look.wireframe = look.wireframe;
  if (look.balanced_columns) options.columns = render::ClipOptions::kBalancedColumns;
  return options;
}

Comparison build_comparison(const ComparisonSpec& spec) {
  if (spec.panels.empty()) {
    throw UsageError("compare: give at least one " + spec.names.panel + " (caption, rig, track)");
  }
  Comparison out;
  out.options = clip_options(spec.look);
  const PosedTrack& first = spec.panels.front();
  for (size_t i = 1; i < spec.panels.size(); ++i) {
    if (spec.panels[i].track.frames != first.track.frames) {
      throw UsageError(spec.names.panel + " " + spec.panels[i].caption + ": " +
                       spec.panels[i].name + " has other frames than " + first.name);
    }
  }
  out.timeline = render::timeline_of(first.track);
  out.rows = select_rows(first.track.frames, spec.selection);
  if (out.rows.empty()) throw UsageError(spec.names.frames + ": selects no frame of the track");
  const std::vector<int> strip_rows = spec.strip_over_timeline ? std::vector<int>() : out.rows;

  // The source: a video, a folder / pattern of images, or a performance shown on a rig.
  std::vector<render::ClipPanel> leading;
  if (spec.source == ComparisonSpec::Source::video) {
    render::ClipPanel source;
    source.caption = "source video";
    source.video = spec.source_media;
    out.source_video = spec.source_media;
    leading.push_back(std::move(source));
  } else if (spec.source == ComparisonSpec::Source::images) {
    render::ClipPanel source;
    source.caption = "source";
    source.image_pattern = spec.source_media;
    leading.push_back(std::move(source));
  } else if (spec.source == ComparisonSpec::Source::performance) {
    const PosedTrack& performance = spec.source_performance;
    const std::string caption = "source: " + (performance.rig ? performance.rig->name : "");
    leading.push_back(posed_panel(caption, performance, nullptr, spec, out));
  }

  const bool guesses = spec.examples.has_value() || !spec.extrapolation.empty();
  std::vector<render::ClipPanel> methods;
  for (const PosedTrack& method : spec.panels) {
    methods.push_back(posed_panel(method.caption, method, nullptr, spec, out));
    methods.back().guesses = guesses;
    if (spec.plot_each_panel) {
      render::add_track_curves(method.track, spec.plot, strip_rows, " (" + method.caption + ")",
                               spec.names.plot, method.name, out.options.curves);
    }
  }
  if (!spec.plot_each_panel) {
    render::add_track_curves(first.track, spec.plot, strip_rows, "", spec.names.plot, first.name,
                             out.options.curves);
  }
  out.options.curves_over_run = !spec.strip_over_timeline;

  // With a truth: the truth beside the methods, each method's error view under it.
  if (spec.truth) {
    if (!(spec.error_max_mm >= 0.0)) {
      throw UsageError(spec.names.error_max + ": expected >= 0 (0: automatic)");
    }
    const render::ClipPanel truth = posed_panel("truth", *spec.truth, first.rig, spec, out);
    out.options.error.max_mm = spec.error_max_mm;
    out.panels =
        render::truth_error_panels(std::move(leading), truth, std::move(methods), out.options);
  } else {
    out.panels = std::move(leading);
    for (auto& panel : methods) out.panels.push_back(std::move(panel));
  }

  // Where the mapping guesses: marked panels, a shaded strip, the labelled frames ticked.
  if (spec.examples) {
    mark_examples(spec, strip_rows, out);
  } else if (!spec.extrapolation.empty()) {
    render::mark_guessing(out.timeline, spec.extrapolation, spec.labelled, strip_rows, out.options);
  }
  ReviewSubject subject = spec.subject;
  subject.methods.clear();
  for (const PosedTrack& method : spec.panels) subject.methods.push_back(method.caption);
  apply_review(spec.review, subject, out.options);
  return out;
}

}  // namespace pipeline
