#pragma once
// Live Link Face CSV takes (Epic's iPhone app):
//
//   Timecode,BlendShapeCount,EyeBlinkLeft,...,TongueOut,HeadYaw,...,RightEyeRoll
//   16:48:40:03.242,61,0.0123,...
//   16:48:52:29.134,0                  <- tracking lost: only the timecode and a count of 0
//
// Recognized by its first two header cells `Timecode` and `BlendShapeCount` (or the variant
// `BlendshapeCount`, any case). Channels: every header name after the count, in file order (the
// 52 ARKit shapes in PascalCase and the 9 head/eye angles).
//
// Timecode `HH:MM:SS:FF.fff`: FF.fff is a frame number *with a fractional sub-frame* at 60 frames
// per second. The takes in shared/data show it: FF runs 0..59, consecutive rows step by 2.000
// (minus a slow drift of about 0.0004 per row in the fraction) and rarely by 4 where a frame was
// dropped, i.e. 30 fps data stamped with a 60 fps timecode. Seconds = HH*3600 + MM*60 + SS +
// FF.fff/60. A timecode that goes back by more than 12 hours is taken as passing midnight.
//
// Frame rate: the median spacing of consecutive timecodes, snapped to the nearest standard rate
// (23.976, 24, 25, 29.97, 30, 48, 50, 59.94, 60, 90, 120, 240) when within 1%, otherwise kept as
// measured; the choice is recorded in Sequence::notes. ReadOptions::fps overrides it.
//
// Frame indices follow the timecodes, so dropped frames are visible as gaps: the first row is
// frame 0 and each later row adds max(1, round(spacing * fps)) to the previous index. Accumulating
// rounded steps (rather than rounding the distance to the first row) keeps the clock drift of long
// takes from producing a spurious gap or a repeated index.
//
// Rows that hold only a timecode and 0 (or fewer values than the header names, with count 0) are
// frames where tracking was lost: kept, marked invalid (Sequence::valid = 0), values 0. Any other
// row must hold exactly as many numbers as the header names, and its count cell must be the number
// of values or 0.
//
// MediaPipe Face Landmarker blendshapes exported in this layout (camelCase names such as
// `browDownLeft`, no `tongueOut`) read the same way; their `_neutral` column, a score of the
// neutral face rather than a shape, is left out (with a note).

#include <cstdint>
#include <string>
#include <vector>

#include "sequence/sequence.h"
#include "sequence/sequence_io.h"

namespace retarget {

// True when the header row's first two cells are those of a Live Link Face take.
bool is_livelinkface_header(const std::string& first_line);

// Seconds since midnight of a `HH:MM:SS:FF.fff` timecode (FF at 60 per second); false when the
// text is not one.
bool parse_livelinkface_timecode(const std::string& text, double& seconds);
// The inverse, for display: `HH:MM:SS:FF.fff`.
std::string format_livelinkface_timecode(double seconds);

Sequence parse_livelinkface(const std::string& text, const std::string& file,
                            const ReadOptions& options = {});
Sequence read_livelinkface(const std::string& path, const ReadOptions& options = {});

// The rate of Live Link Face frames from `timecodes` (seconds, increasing): median spacing,
// snapped to a standard rate when within 1%. `note` says what was measured (from `source`) and
// chosen.
double infer_fps(const std::vector<double>& timecodes, std::string* note = nullptr,
                 const std::string& source = "timecodes");

// Frame rate and frame indices of rows stamped with increasing `times` (seconds): the rate is
// infer_fps(times) (noted, "inferred from <source>") or `fps_override` when > 0; the first row is
// frame 0 and each later row adds max(1, round(spacing * fps)). Sets seq.fps, seq.frames and adds
// the note; returns the number of frames skipped (gaps). Shared by every timestamped format.
// The rate of frames `spacing` seconds apart, snapped to a standard rate when within 1%; `note`
// says "frame rate inferred from <how> <spacing> s = ..." (how: "timecodes: median spacing").
double fps_from_spacing(double spacing, const std::string& how, std::string* note = nullptr);

int64_t assign_frames_from_times(Sequence& seq, const std::vector<double>& times,
                                 double fps_override, const std::string& source);

}  // namespace retarget
