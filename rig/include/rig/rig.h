#pragma once
// A character's rig: a neutral mesh, sparse blendshape deltas, controls with driven-key curves,
// combination shapes and joints. (Contract shared with render/ and cli/; rig/ fills it in.)

#include <Eigen/Core>
#include <string>
#include <vector>

#include "rig/mesh.h"

namespace rig {

struct Rig;  // defined by rig/ (rig_description.h or similar)

struct LoadOptions {
  std::string data_root;  // resolves "data:" relative paths in a rig JSON (e.g. ../shared/data)
};

// spec: a *.rig.json path, "builtin:actor" or "builtin:character".
Rig load_rig(const std::string& spec, const LoadOptions& options = {});

}  // namespace rig
