#pragma once
// A review clip's marks beyond its panels: the layout of a clip with a known truth (the truth,
// the methods and each method's error view under it), where the mapping guesses (outlines on
// the panels, shading and ticks on the curve strip), and curves of chosen channels for the strip.

#include <cstdint>
#include <string>
#include <vector>

#include "render/clip.h"
#include "render/compositor.h"
#include "render/timeline.h"
#include "sequence/sequence.h"

namespace render {

// Where the mapping guesses: `flag` (per timeline row, retarget::extrapolation) into
// options.extrapolation, and the curve strip's shading (rows over 1) and ticks (the rows of
// `labelled`, frame numbers) over `rows`, the strip's frames (empty: every timeline row). Throws
// std::invalid_argument when `flag` is not one value per timeline row.
void mark_guessing(const ClipTimeline& timeline, std::vector<double> flag,
                   const std::vector<int64_t>& labelled, const std::vector<int>& rows,
                   ClipOptions& options);

// The panels of a clip with a known truth: `leading` (a source, say), `truth`, `methods`, then a
// second row with each method's error view (caption "error: " + the method's) under it, blank
// cells under the leading panels and the truth. Sets options.columns to the row's length. Each
// method must be a rig panel with the truth's vertex count (checked by ClipRenderer).
std::vector<ClipPanel> truth_error_panels(std::vector<ClipPanel> leading, ClipPanel truth,
                                          std::vector<ClipPanel> methods, ClipOptions& options);

// Appends the channels `names` of `track` to `curves`, each over `rows` (empty: every row) and
// named name + label_suffix. Throws rigmap::InputError(option, ...) for a name that is not a
// channel of the track (`track_name` in the message).
void add_track_curves(const retarget::Sequence& track, const std::vector<std::string>& names,
                      const std::vector<int>& rows, const std::string& label_suffix,
                      const std::string& option, const std::string& track_name, CurveSet& curves);

}  // namespace render
