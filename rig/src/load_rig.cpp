#include <filesystem>

#include "rig/builtin.h"
#include "rig/error.h"
#include "rig/rig.h"
#include "rig/rig_io.h"

namespace fs = std::filesystem;

namespace rig {

Rig load_rig(const std::string& spec, const LoadOptions& options) {
  const std::string prefix = "builtin:";
  if (spec.rfind(prefix, 0) == 0) return builtin_rig(spec.substr(prefix.size()));
  if (fs::is_directory(spec)) return import_obj_folder(spec, options);
  if (!fs::exists(spec)) throw InputError(spec, "", "no such rig file or folder");
  std::string ext = fs::path(spec).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".json") return read_rig_json(spec, options);
  if (ext == ".glb" || ext == ".gltf") return import_gltf(spec, options);
  throw InputError(spec, "",
                   "cannot read a rig from this (expected a .rig.json, a folder of OBJs, a "
                   ".glb/.gltf, or builtin:ict-character / builtin:ict-actor / builtin:actor / "
                   "builtin:character)");
}

}  // namespace rig
