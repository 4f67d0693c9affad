#pragma once
// Face trackers' exports besides Live Link Face (livelinkface.h). Each is recognized by content
// (sequence_io.h), read into a Sequence whose channel names bind like any other
// (channel_names.h), and refused with the file, line and column of the first thing wrong.
//
// NVIDIA Audio2Face blendshape JSON (its "Export blendshape weights" JSON):
//
//   {"exportFps": 30, "trackPath": "...", "numPoses": 52, "numFrames": 120,
//    "facsNames": ["eyeBlinkLeft", ...],            <- numPoses unique names
//    "weightMat": [[0.01, 0.0, ...], ...],          <- numFrames rows of numPoses finite numbers
//    "joints": ["jaw", ...], "rotations": [...], "translations": [...]}   <- optional
//
//   Channels: facsNames, in order; frames 0 .. numFrames-1, all valid, at exportFps (> 0;
//   ReadOptions::fps overrides it). `joints`, `rotations` and `translations` (the jaw, eye and
//   tongue transforms of newer exports) are skipped with a note naming the joints: rigmap reads
//   the blendshape weights. Other keys (trackPath) are skipped. numPoses and numFrames must match
//   facsNames and weightMat; a key given twice is an error.
//
// OpenFace 2 CSV (FeatureExtraction / FaceLandmarkVidMulti output):
//
//   frame, face_id, timestamp, confidence, success, gaze_0_x, ..., gaze_angle_x, gaze_angle_y,
//   eye_lmk_x_0, ..., pose_Tx, pose_Ty, pose_Tz, pose_Rx, pose_Ry, pose_Rz, x_0, ..., p_scale, ...,
//   AU01_r, ..., AU45_r, AU01_c, ..., AU45_c
//   1, 0, 0.000, 0.98, 1, ...
//
//   Recognized by its first header cells `frame, face_id, timestamp, confidence, success` (or the
//   OpenFace 1 header without face_id); names may be padded with spaces (OpenFace writes ", ").
//   Channels: the AU intensities `AUxx_r` named `AUxx` (so that the `_r` is not read as a right
//   side), then `gaze_angle_x`, `gaze_angle_y`, `pose_Rx`, `pose_Ry`, `pose_Rz` where present.
//   AU names are not mapped to ARKit shapes: an action unit is not one blendshape (AU12 is both
//   mouth corners), and the retargeting fit learns the mapping from the examples anyway. Left out
//   (with a note): AU presence `AUxx_c` (checked to be 0 or 1), landmarks, gaze vectors, head
//   translation, shape parameters; their cells are not parsed. The intensities are 0-5: with
//   ReadOptions::scale = kAutoScale they are brought to 0-1 (apply_scale).
//   Rows: `frame` is OpenFace's 1-based frame number (frame index = frame - 1); rows of other
//   faces than ReadOptions::face (default: the first row's face_id) are skipped, with a note
//   listing the faces; frames must increase within a face. A row with success 0 or confidence
//   below ReadOptions::min_confidence (default 0.8) is marked invalid, values 0. The frame rate
//   is inferred from `timestamp` (seconds) like Live Link Face's, or ReadOptions::fps.
//
// MediaPipe Face Landmarker blendshapes (JSON as people dump the task's results):
//
//   [{"timestamp": 0.033, "blendshapes": [{"categoryName": "_neutral", "score": 0.9}, ...]}, ...]
//   or one such object a line (JSON Lines)
//
//   Channels: the categoryName values of the first frame with blendshapes, in order, without
//   `_neutral` (a score of the neutral face, not a shape); MediaPipe has no `tongueOut`, and none
//   is needed. Every other frame must have the same categories (in any order); a frame with an
//   empty `blendshapes` list (no face found) is kept, marked invalid. `timestamp` is in seconds,
//   or in milliseconds when the key is `timestamp_ms` / `timestampMs` or the median spacing of
//   consecutive timestamps is above 1 (noted); it must increase. Frame indices and rate follow
//   the timestamps as for Live Link Face (ReadOptions::fps overrides); without timestamps (in no
//   frame) the frames are 0, 1, 2, ... at ReadOptions::fps or 30. Other keys (`index`,
//   `displayName`, landmarks) are skipped. MediaPipe blendshapes in the Live Link Face CSV layout
//   are read by the Live Link Face reader.

#include <string>

#include "sequence/sequence.h"
#include "sequence/sequence_io.h"

namespace retarget {

// Content tests used by sniffing (only the start of the text is looked at).
bool is_openface_header(const std::string& first_line);
bool looks_like_audio2face(const std::string& text);
bool looks_like_mediapipe(const std::string& text);

Sequence parse_audio2face(const std::string& text, const std::string& file,
                          const ReadOptions& options = {});
Sequence parse_openface(const std::string& text, const std::string& file,
                        const ReadOptions& options = {});
Sequence parse_mediapipe(const std::string& text, const std::string& file,
                         const ReadOptions& options = {});

}  // namespace retarget
