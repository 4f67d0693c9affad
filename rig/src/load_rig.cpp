#include <filesystem>

#include "rig/builtin.h"
#include "rig/error.h"
#include "rig/rig.h"

namespace rig {

Rig load_rig(const std::string& spec, const LoadOptions& options) {
  (void)options;
  const std::string prefix = "builtin:";
  if (spec.rfind(prefix, 0) == 0) return builtin_rig(spec.substr(prefix.size()));
  throw InputError(spec, "", "cannot read a rig from this (expected a .rig.json, a folder of OBJs, a .glb/.gltf, or builtin:actor / builtin:character)");
}

}  // namespace rig
