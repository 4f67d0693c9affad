#pragma once
// A linear map (retarget/linear_map.h) as a Python script that rebuilds it inside a DCC, so that
// the tracker drives the rig live without rigmap: `rigmap export-map --format maya-py` and
// `--format blender-py` (docs/maps.md). Each output is
//   control = clamp(offset + sum_k weight_k * source_k, lower, upper)
// The script holds the map as data (MAP) and the names it expects as constants at its top, which
// the options below fill in and a user may edit; running it again rebuilds what it built.
//
// Maya (maya.cmds; the Script Editor's Python tab or mayapy): per control, multiplyDivide nodes
// (three terms each: input1 <- the source attribute, input2 = the weight), one plusMinusAverage
// summing them and the offset, and a clamp node where the control is clamped, named
// <prefix><control>_mul<i>, _sum, _clamp; the last output is connected to the target attribute.
// Missing source/target nodes are created as transforms and missing attributes added as keyable
// doubles (the script prints what it added).
//
// Blender (bpy, 2.8 or later; the Text Editor or `blender -b --python`): one driver per control
// of type SCRIPTED with a simple expression (no Python auto-run needed) over variables of type
// SINGLE_PROP that read the source object's custom properties. Blender caps an expression at 255
// characters, so a control with many terms sums partial sums, each driven likewise and kept as a
// custom property of a helper Empty. Targets: the shape keys of a mesh object named as the
// controls (their slider range widened to the clamp, else to Blender's -10..10), or custom
// properties of an object (added when missing).

#include <string>

#include "retarget/linear_map.h"

namespace retarget {

struct MayaScriptOptions {
  std::string source_node = "LiveLinkFace";   // the node whose attributes carry the curves
  std::string source_attribute = "{source}";  // its attribute for a curve; {source}: its name
  std::string target = "rigmap_controls.{control}";  // node.attribute; {control}: its name
  std::string prefix = "rigmap_";                    // the network's node names
};

struct BlenderScriptOptions {
  std::string source_object = "LiveLinkFace";        // custom properties named as the source curves
  std::string target_object = "Face";                // the character's mesh object (or any object)
  bool shape_keys = true;                            // false: custom properties of target_object
  std::string parts_object = "rigmap_partial_sums";  // the helper Empty for long sums
};

// `origin` (the model file, say) goes into the script's heading. Throws InputError for a name
// that the script cannot hold or a pattern without its placeholder.
std::string maya_script(const LinearMap& map, const MayaScriptOptions& options,
                        const std::string& origin);
std::string blender_script(const LinearMap& map, const BlenderScriptOptions& options,
                           const std::string& origin);

}  // namespace retarget
