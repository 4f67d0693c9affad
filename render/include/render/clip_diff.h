#pragma once
// Comparing two clips frame by frame (`rigmap diff`): what a side is (a folder of frames, a
// frame_%05d.png pattern, a video, one image, or a job's output folder), pairing frames by their
// frame numbers, and replacing a reference by a new clip in one step (`--update`).

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "render/image.h"
#include "render/image_diff.h"

namespace render {

struct FrameSet {
  std::string spec;  // as given
  enum class Kind { folder, pattern, video, image, job } kind = Kind::folder;
  std::map<int64_t, std::string> files;  // frame number -> image file (all kinds but video)
  std::string video;                     // the video file (frames numbered 0, 1, ... in order)
  int64_t video_frames = 0;              // counted by decoding when the container does not say
  double fps = 0.0;                      // when known (a video, a job's clip.json), else 0
  std::string pattern;                   // the file-name pattern of a pattern or folder set
  std::string directory;                 // where the frame files are
  std::vector<std::string> tracks;       // a job folder's parameter tracks (CSV files)
  std::vector<int64_t> numbers() const;  // every frame number, increasing
};

// Opens one side of a comparison. A folder holds images whose names end in their frame number
// (frame_00012.png); a folder with a manifest.json is a job's output folder (its frames folder
// or video, and its tracks); a path with a printf conversion (%05d, %d) is a pattern; .mp4,
// .mov, .mkv, .avi, .webm are videos; any other file is one image (frame 0). Throws
// rig::InputError naming the path when it is none of these or holds no frame.
FrameSet open_frame_set(const std::string& spec);

enum class FrameStatus { compared, missing, extra };  // missing: not in ACTUAL; extra: only there
const char* frame_status_name(FrameStatus s);

struct FrameDiff {
  int64_t frame = 0;
  FrameStatus status = FrameStatus::compared;
  ImageDiffStats stats;             // status compared only
  Verdict verdict = Verdict::pass;  // a missing / extra frame: warn, or fail with fail_missing
  std::string reason;               // why it is not a pass
};

struct ClipDiffOptions {
  DiffThresholds thresholds;
  bool fail_missing = false;  // missing and extra frames fail the clip (default: they warn)
  int threads = 0;            // 0 = the machine's cores
};

struct ClipDiff {
  std::vector<FrameDiff> frames;  // every frame number of either side, increasing
  Verdict verdict = Verdict::pass;
  int compared = 0, missing = 0, extra = 0;
  int passed = 0, warned = 0, failed = 0;  // of the compared frames
};

// Compares the frames that both sides have, in parallel (results do not depend on the thread
// count), and lists the others. Two files with the same bytes are equal without decoding (only
// their header is read). Whole-clip verdict: fail when a frame fails, else warn when a
// frame warns or a frame is missing or extra, else pass. Throws rig::InputError naming the file
// (or the video and frame) that cannot be read.
ClipDiff diff_clips(const FrameSet& expected, const FrameSet& actual,
                    const ClipDiffOptions& options);

// Reads frame `number` of a set (a video decodes from the start: use it for a few frames).
Image read_frame(const FrameSet& set, int64_t number);

// Makes `reference` (a folder or pattern, or a video or image file) hold exactly the frames of
// `actual`, in one step: a folder is built beside it under a temporary name and exchanged with
// the old one by one rename (renameat2 RENAME_EXCHANGE; where the file system refuses, the old
// folder is renamed aside first), then the old one is removed; a file is copied to a temporary
// name and renamed. Frame files keep their bytes when the formats agree. A reference that does
// not exist is created. Throws rig::InputError when the kinds cannot agree (frames into a
// video) and std::runtime_error when writing fails (the old reference is then intact).
void bless_frames(const FrameSet& actual, const std::string& reference);

}  // namespace render
