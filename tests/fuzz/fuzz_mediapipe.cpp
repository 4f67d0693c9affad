// libFuzzer target: MediaPipe Face Landmarker blendshape JSON, an array of frames or one frame a
// line (retarget::parse_mediapipe, from memory), then a write of what was read.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_util.h"
#include "sequence/sequence_io.h"
#include "sequence/trackers.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  fuzz::expect_clean([&] {
    retarget::Sequence s = retarget::parse_mediapipe(text, "fuzz.json");
    retarget::apply_scale(s, retarget::kAutoScale);
    if (s.num_frames() > 0) retarget::write_sequence(s, fuzz::scratch_dir() + "/out.csv");
  });
  return 0;
}
