// libFuzzer target: fitted-model JSON (retarget::load_model, which takes a path: the input is
// written to a scratch file first).
#include <cstddef>
#include <cstdint>

#include "fuzz_util.h"
#include "retarget/model_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = fuzz::write_file("model.json", data, size);
  fuzz::expect_clean([&] { (void)retarget::load_model(path); });
  return 0;
}
