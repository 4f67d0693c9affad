// libFuzzer target: NVIDIA Audio2Face blendshape JSON (retarget::parse_audio2face, from memory),
// then the scale rule and a write of what was read.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_util.h"
#include "sequence/sequence_io.h"
#include "sequence/trackers.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  fuzz::expect_clean([&] {
    retarget::Sequence s = retarget::parse_audio2face(text, "fuzz.json");
    retarget::apply_scale(s, retarget::kAutoScale);
    if (s.num_frames() > 0) retarget::write_sequence(s, fuzz::scratch_dir() + "/out.csv");
  });
  return 0;
}
