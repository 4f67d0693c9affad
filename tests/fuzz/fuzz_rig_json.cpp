// libFuzzer target: rig descriptions (rig::read_rig_json, path only). The scratch folder holds a
// copy of the small quad OBJ set (tests/data/rig/objset) so that "neutral.obj", "up.obj",
// "wide.obj" (relative) and "data:objset/..." paths resolve.
#include <cstddef>
#include <cstdint>
#include <filesystem>

#include "fuzz_util.h"
#include "rig/rig_io.h"

#ifndef RIGMAP_TEST_DATA
#error "RIGMAP_TEST_DATA must name tests/data"
#endif

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  namespace fs = std::filesystem;
  static const bool ready = [] {
    const std::string src = std::string(RIGMAP_TEST_DATA) + "/rig/objset";
    fs::create_directories(fuzz::scratch_dir() + "/objset");
    for (const auto& e : fs::directory_iterator(src)) {
      fs::copy_file(e.path(), fuzz::scratch_dir() + "/" + e.path().filename().string(),
                    fs::copy_options::overwrite_existing);
      fs::copy_file(e.path(), fuzz::scratch_dir() + "/objset/" + e.path().filename().string(),
                    fs::copy_options::overwrite_existing);
    }
    return true;
  }();
  (void)ready;
  const std::string path = fuzz::write_file("fuzz.rig.json", data, size);
  rig::LoadOptions options;
  options.data_root = fuzz::scratch_dir();
  fuzz::expect_clean([&] { (void)rig::read_rig_json(path, options); });
  return 0;
}
