#pragma once
// The timeline of a clip and its timecode: the frame numbers of the rows a clip shows, the time
// of each row on the take's clock, and timecode text (HH:MM:SS:FF) read, written and shifted.
//
// A row's time is the take's timecode when it has one per row (Live Link Face: seconds since
// midnight), else frame / fps.

#include <cstdint>
#include <string>
#include <vector>

#include "sequence/sequence.h"

namespace render {

// The frames of a clip: frame numbers, their times and the rate (a track's).
struct ClipTimeline {
  std::vector<int64_t> frames;    // frame number of each row
  std::vector<double> timecodes;  // seconds of each row; empty: frame / fps
  double fps = 30.0;
};
ClipTimeline timeline_of(const retarget::Sequence& track);

// `count` rows evenly spread over `rows` (first and last included), at most rows.size().
std::vector<int> spread_rows(const std::vector<int>& rows, int count);

// The time of timeline row `row` in seconds on the take's clock (above); 0 past the end.
double row_seconds(const ClipTimeline& take, int row);

// The timecode HH:MM:SS:FF of timeline row `row` at `fps` (the video's rate): its time on the
// take's clock, wrapped at midnight.
std::string row_timecode(const ClipTimeline& take, int row, double fps);

// Frames a second as timecode counts them: `fps` rounded (29.97 counts 30), 30 when unknown.
long timecode_rate(double fps);

// "HH:MM:SS:FF" for a time in seconds at `fps` frames per second (FF rounds down).
std::string format_timecode(double seconds, double fps);

// "HH:MM:SS:FF" (any one-character separators, as FFmpeg writes drop-frame ';') as a count of
// frames since midnight at `fps` rounded to whole frames a second, as timecode counts. False when
// `text` is not a timecode.
bool parse_timecode(const std::string& text, double fps, long long& frames);

// `timecode` (HH:MM:SS:FF at `fps`) `frames` earlier, wrapped at midnight: the timecode of a
// video's first frame when `frames` lead-in frames (a slate) come before the clip's first.
// Empty stays empty; text that is not a timecode is returned as it is.
std::string timecode_frames_before(const std::string& timecode, int frames, double fps);

}  // namespace render
