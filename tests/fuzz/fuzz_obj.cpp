// libFuzzer target: OBJ blendshape sets through rigmap's own loading and validation
// (rig::import_obj_folder: read_mesh on every OBJ through OpenMesh, material groups from the
// text, vertex/face checks against the neutral, sparse deltas). The input is split at the first
// line `#shape` into neutral.obj and shape.obj (no marker: the neutral alone, read with
// rig::read_mesh); both go into a fresh scratch folder.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

#include "fuzz_util.h"
#include "rig/mesh_io.h"
#include "rig/rig_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  namespace fs = std::filesystem;
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::string dir = fuzz::scratch_dir() + "/set";
  std::error_code ec;
  fs::remove_all(dir, ec);
  fs::create_directories(dir);
  const size_t cut = text.find("\n#shape");
  const std::string neutral = text.substr(0, cut);
  const std::string n = fuzz::write_file(
      "set/neutral.obj", reinterpret_cast<const uint8_t*>(neutral.data()), neutral.size());
  if (cut == std::string::npos) {
    fuzz::expect_clean([&] { (void)rig::read_mesh(n); });
    return 0;
  }
  const std::string shape = text.substr(cut + 7);
  fuzz::write_file("set/shape.obj", reinterpret_cast<const uint8_t*>(shape.data()), shape.size());
  fuzz::expect_clean([&] { (void)rig::import_obj_folder(dir); });
  return 0;
}
