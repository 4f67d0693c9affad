// libFuzzer target: generic CSV sequences (retarget::parse_csv, the from-memory entry point).
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_util.h"
#include "sequence/csv.h"
#include "sequence/sequence_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  fuzz::expect_clean([&] {
    const retarget::Sequence s = retarget::parse_csv(text, "fuzz.csv");
    // What was read must be writable: write_csv asserts finite values.
    if (s.num_frames() > 0) retarget::write_sequence(s, fuzz::scratch_dir() + "/out.csv");
  });
  return 0;
}
