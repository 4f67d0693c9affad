#pragma once
// A source's handedness: channels that trade values (`--swap A,B`) and mirroring (`--mirror`, a
// mirrored camera: every left/right pair traded). ReadOptions::swap and ::mirror ask for them;
// read_sequence applies them after the scale, so every front door (commands, job files, Python)
// reads a source alike.
//
// Mirroring, by canonical channel name (channel_names.h):
//  - every sided pair trades values (`eyeBlinkLeft` <-> `eyeBlinkRight`, `LeftEyeYaw` <->
//    `RightEyeYaw`, `brow_L` <-> `brow_R`), and so do ARKit's directional shapes `JawLeft` <->
//    `JawRight` and `MouthLeft` <-> `MouthRight`; OpenFace's two gaze vectors `gaze_0_*` <->
//    `gaze_1_*`;
//  - angles about the vertical and the viewing axis change sign: Live Link Face's `HeadYaw`,
//    `HeadRoll` and each eye's `Yaw` and `Roll`; OpenFace's `pose_Tx`, `pose_Ry`, `pose_Rz`,
//    `gaze_angle_x` and the gaze vectors' `_x`;
//  - a channel without a partner (a sided shape whose other side the source lacks) is left as
//    it is and named in the note.
// Then each swap trades its two channels (names matched exactly, else by canonical form).

#include <string>
#include <utility>
#include <vector>

#include "sequence/sequence.h"

namespace retarget {

using ChannelSwap = std::pair<std::string, std::string>;

// "A,B" -> {A, B}. Throws InputError(where, ...) for anything else ("A", "A,", "A,B,C", "A,A").
ChannelSwap parse_channel_swap(const std::string& text, const std::string& where);

// Mirrors `s` (when `mirror`), then applies `swaps`, adding notes that start "mirror: " and
// "swap: ". Throws InputError(file, ...) naming a swap's channel that `s` does not have (and the
// channels it has), or a swap of a channel with itself.
void apply_handedness(Sequence& s, bool mirror, const std::vector<ChannelSwap>& swaps,
                      const std::string& file);

}  // namespace retarget
