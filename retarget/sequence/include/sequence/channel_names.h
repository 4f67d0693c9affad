#pragma once
// Channel names across conventions, so that a Live Link Face take (ARKit PascalCase:
// `EyeBlinkLeft`), an ARKit camelCase track (`eyeBlinkLeft`) and an ICT-FaceKit or Maya rig
// (`eyeBlink_L`) bind to each other without a mapping table.
//
// The canonical form (canonical_channel_name):
//  1. Anything up to the last ':', '|' or '.' is a namespace, DAG path or node and is dropped
//     (`blendShape1.eyeBlink_L` -> `eyeBlink_L`).
//  2. A side is read from the end of the name: `_L`/`_R` (either case, also after '-' or ' '),
//     `_Left`/`_Right`/`_left`/`_right`, or a camel-case `Left`/`Right` after a lower-case letter
//     or digit (`EyeBlinkLeft`); or from the start: `Left`/`Right` before an upper-case letter
//     (`LeftEyeYaw`), or `L_`/`R_`/`left_`/`right_`.
//  3. Directional shapes: ARKit's JawLeft, JawRight, MouthLeft, MouthRight move the jaw or the
//     mouth to one side; they are not sided copies of a `jaw`/`mouth` shape. When the rest of the
//     name is `jaw` or `mouth` and the side was spelled as a word (Left/Right), the word stays part
//     of the name: `JawLeft`, `jawLeft`, `jaw_left` -> `jawleft` (ICT's `jawLeft`), while `jaw_L`
//     stays `jaw_l` (and binds to nothing in ARKit).
//  4. The rest is lower-cased and loses '_', '-' and spaces; the side, if any, is appended as
//     `_l` or `_r`.
//  So `EyeBlinkLeft`, `eyeBlinkLeft`, `eyeBlink_L` -> `eyeblink_l`; `JawOpen` -> `jawopen`;
//  `LeftEyeYaw` -> `eyeyaw_l`; `CheekPuff` -> `cheekpuff`.
//
// Binding (bind_channels): a target binds to the source with the same canonical form. A sided
// target with no sided source takes the unsided source of the same name, so ARKit's single
// `CheekPuff` and `BrowInnerUp` drive ICT's `cheekPuff_L`/`_R` and `browInnerUp_L`/`_R`. Nothing
// else is inferred: names that match nothing (ARKit's `TongueOut` on an ICT rig, ICT's
// `cheekRaiser_L`) are reported in the unmatched lists, never guessed.

#include <string>
#include <vector>

namespace retarget {

std::string canonical_channel_name(const std::string& name);

struct ChannelBinding {
  // For each target name (in order), the index of the source channel that drives it, or -1.
  std::vector<int> source_of_target;
  // Target names bound through an unsided source (CheekPuff -> cheekPuff_L and cheekPuff_R).
  std::vector<std::string> shared_from_unsided;
  std::vector<std::string> unmatched_source;  // sources that drive no target
  std::vector<std::string> unmatched_target;  // targets no source drives
  // Source names whose canonical form repeats an earlier source's (the earlier one is used).
  std::vector<std::string> ambiguous_source;

  int num_bound() const;
};

ChannelBinding bind_channels(const std::vector<std::string>& source,
                             const std::vector<std::string>& target);

// The face region of a channel, from its canonical name's start: "brows" (brow*), "eyes" (eye*),
// "jaw" (jaw*, mouthclose: the lips held shut as the jaw opens), "mouth" (the other mouth*,
// tongue*), "cheeks" (cheek*), "nose" (nose*), "head" (head*); "" for anything else.
std::string face_region(const std::string& name);

// The 52 ARKit blendshape names in PascalCase, in Live Link Face's column order.
const std::vector<std::string>& arkit_blendshape_names();

}  // namespace retarget
