// libFuzzer target: Maya ASCII .anim (retarget::parse_anim, then sampling with anim_to_sequence
// and writing the samples back as .anim).
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_util.h"
#include "sequence/anim.h"
#include "sequence/sequence_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  fuzz::expect_clean([&] {
    const retarget::AnimFile anim = retarget::parse_anim(text, "fuzz.anim");
    const retarget::Sequence s = retarget::anim_to_sequence(anim, "fuzz.anim");
    if (s.num_frames() > 0) retarget::write_sequence(s, fuzz::scratch_dir() + "/out.csv");
  });
  return 0;
}
