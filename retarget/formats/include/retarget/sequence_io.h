#pragma once
// Reading and writing sequences in every format users bring: generic CSV, Live Link Face CSV,
// Maya ASCII .anim. The format is chosen by content first (a Live Link Face header, an
// `animVersion` line) and by extension second (.csv, .anim).
//
// Reading:  .csv whose header starts `Timecode,BlendShapeCount` (or `BlendshapeCount`) -> Live Link
//           Face (livelinkface.h); any other .csv -> generic CSV (csv.h); .anim or a file that
//           starts with `animVersion` -> Maya .anim (anim.h).
// Writing:  .csv -> generic CSV (a `frame` column, then the channels; a `valid` column when frames
//           marked invalid are kept); .anim -> Maya .anim, one curve per channel.

#include <string>
#include <vector>

#include "retarget/sequence.h"

namespace retarget {

struct ReadOptions {
  // Frame rate. Generic CSV carries none: 0 means 30. For Live Link Face and .anim, 0 means the
  // inferred (timecodes) or declared (timeUnit) rate, and a value overrides it (Live Link Face
  // frame indices and .anim sample times follow it).
  double fps = 0.0;
  // .anim: read only the curves of this node ("" = all nodes). See anim.h for channel names.
  std::string node;
  // Generic CSV with a `frame` column: accept the rows in any frame order and sort them by frame
  // (examples files, which artists list in the order they posed them). A repeated frame is still
  // an error naming both lines. Off: frames must increase.
  bool any_frame_order = false;
};

struct WriteOptions {
  std::string node = "rig";           // .anim: the node the curves belong to
  bool drop_invalid = false;          // leave out frames marked invalid (else kept, values 0)
  std::vector<std::string> channels;  // write only these channels, in this order (empty = all)
};

enum class SequenceFormat { kUnknown, kCsv, kLiveLinkFace, kAnim };

// What read_sequence would read `path` as, by content and extension, without parsing all of it.
// kUnknown when neither says it is a sequence (e.g. an .obj). Throws InputError when the file
// does not exist or is a directory.
SequenceFormat sniff_sequence_format(const std::string& path);

// Reads a sequence; throws InputError naming the file, line and column on bad input.
Sequence read_sequence(const std::string& path, const ReadOptions& options = {});

// Writes by extension (.csv, .anim) under a temporary name, renamed when complete. Throws
// InputError for an unknown extension, a channel in options.channels that the sequence lacks, a
// non-finite value or a channel name the format cannot hold; no file is left behind then.
void write_sequence(const Sequence& sequence, const std::string& path,
                    const WriteOptions& options = {});

// The sequence that write_sequence writes: options.channels picked (exact name first, then by
// canonical channel name when that is unique), invalid frames dropped when asked. Throws
// InputError("--channels", ...) for a name that matches no channel.
Sequence select_for_writing(const Sequence& sequence, const WriteOptions& options);

// "Live Link Face CSV", "generic CSV", "Maya .anim" for Sequence::format values.
std::string describe_format(const std::string& format);

}  // namespace retarget
