// libFuzzer target: Live Link Face CSV takes (retarget::parse_livelinkface, from memory). Inputs
// that do not start with the Live Link Face header are given one, so that the fuzzer spends its
// time on the rows.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_util.h"
#include "sequence/livelinkface.h"
#include "sequence/sequence_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  const size_t eol = text.find('\n');
  if (!retarget::is_livelinkface_header(text.substr(0, eol)))
    text = "Timecode,BlendShapeCount,EyeBlinkLeft,JawOpen\n" + text;
  fuzz::expect_clean([&] {
    const retarget::Sequence s = retarget::parse_livelinkface(text, "fuzz.csv");
    if (s.num_frames() > 0) retarget::write_sequence(s, fuzz::scratch_dir() + "/out.csv");
  });
  return 0;
}
