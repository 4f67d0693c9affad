// libFuzzer target: glTF 2.0 / GLB morph targets (rig::import_gltf through tinygltf, path only).
// An input that starts with the GLB magic `glTF` is written as .glb, anything else as .gltf.
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "fuzz_util.h"
#include "rig/rig_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const bool glb = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
  const std::string path = fuzz::write_file(glb ? "fuzz.glb" : "fuzz.gltf", data, size);
  fuzz::expect_clean([&] { (void)rig::import_gltf(path); });
  return 0;
}
