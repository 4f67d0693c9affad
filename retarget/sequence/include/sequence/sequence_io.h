#pragma once
// Reading and writing sequences in every format users bring: generic CSV, Live Link Face CSV,
// Maya ASCII .anim, and the face trackers' exports (trackers.h): NVIDIA Audio2Face blendshape
// JSON, OpenFace 2 CSV, MediaPipe Face Landmarker blendshape JSON. The format is chosen by content
// first, whatever the extension, and by extension second (.csv, .anim):
//
//   a header starting `Timecode,BlendShapeCount` (or `BlendshapeCount`)  -> Live Link Face
//   a header starting `frame, face_id, timestamp, confidence, success`     -> OpenFace
//   a first line starting `animVersion`                                    -> Maya .anim
//   a JSON object with `facsNames`, `weightMat` or `exportFps` keys        -> Audio2Face
//   JSON (an array, or objects one a line) with `categoryName` keys        -> MediaPipe
//   any other .csv -> generic CSV (csv.h); any other .anim -> Maya .anim (anim.h)
//
// Value scale (ReadOptions::scale): trackers that do not write 0-1 weights are brought to 0-1 by
// one rule, applied to the sequence's shape channels only (never to head or eye angles, head
// pose or gaze): see apply_scale().
// Writing:  .csv -> generic CSV (a `frame` column, then the channels; a `valid` column when frames
//           marked invalid are kept); .anim -> Maya .anim, one curve per channel.

#include <string>
#include <utility>
#include <vector>

#include "sequence/sequence.h"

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
  // Factor for the shape channels (blendshape weights, AU intensities), or kAutoScale: detect the
  // range (apply_scale). 1 reads values as written.
  double scale = 1.0;
  // OpenFace: rows whose confidence is below this are marked invalid (as are rows with success 0).
  double min_confidence = 0.8;
  // OpenFace: the face_id to read when several faces were tracked; -1: the first row's face.
  long long face = -1;
  // The source's handedness (sequence/handedness.h), applied after the scale: `mirror` trades
  // every left/right pair and negates yaw and roll (a mirrored camera); then each swap trades two
  // channels (`--swap MouthLeft,MouthRight`).
  bool mirror = false;
  std::vector<std::pair<std::string, std::string>> swap;
};

constexpr double kAutoScale = 0.0;

// Whether channel `j` of `s` holds shape weights or intensities that ReadOptions::scale applies to:
// every channel of an Audio2Face or MediaPipe sequence; otherwise channels named like one of the
// 52 ARKit blendshapes (in any convention canonical_channel_name() reads) or an action unit
// (`AU12`, `AU12_r`). Live Link Face's head and eye angles, OpenFace's pose and gaze are not.
bool is_shape_channel(const Sequence& s, int j);

// Applies ReadOptions::scale to `s` (read_sequence does, after parsing), with a note that starts
// "scale: " (commands print it):
//  - a factor f != 1: multiplies the shape channels by f (every channel when none is a shape
//    channel: the user asked for it);
//  - kAutoScale: OpenFace AU intensities (0-5 by definition) are multiplied by 0.2. Otherwise m,
//    the largest shape-channel value over valid frames, decides: m <= 1.5 -> as written (0-1, a
//    little overshoot allowed); shape channels that are all action units and m <= 5.5 -> 0-5,
//    x 0.2; m <= 110 -> 0-100 (iFacialMocap), x 0.01; larger -> as written, with a note.
void apply_scale(Sequence& s, double scale);

// "auto" -> kAutoScale; a number > 0 -> that factor (`0.01`, `0.2`, `1`). Throws
// InputError(where, ...) otherwise. For --scale and a job's source.scale.
double parse_scale(const std::string& text, const std::string& where);

struct WriteOptions {
  std::string node = "rig";           // .anim: the node the curves belong to
  bool drop_invalid = false;          // leave out frames marked invalid (else kept, values 0)
  std::vector<std::string> channels;  // write only these channels, in this order (empty = all)
};

enum class SequenceFormat {
  kUnknown,
  kCsv,
  kLiveLinkFace,
  kAnim,
  kAudio2Face,
  kOpenFace,
  kMediaPipe
};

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

// "Live Link Face CSV", "generic CSV", "Maya .anim", "NVIDIA Audio2Face JSON", "OpenFace CSV",
// "MediaPipe Face Landmarker JSON" for Sequence::format values.
std::string describe_format(const std::string& format);

}  // namespace retarget
