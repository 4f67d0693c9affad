// libFuzzer target: OpenFace CSV (retarget::parse_openface, from memory). Inputs that do not start
// with an OpenFace header are given one, so that the fuzzer spends its time on the rows; the
// input's length picks the face to read.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_util.h"
#include "sequence/sequence_io.h"
#include "sequence/trackers.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  retarget::ReadOptions options;
  options.face = static_cast<long long>(size % 4) - 1;  // -1 (the first row's), 0, 1, 2
  std::string text(reinterpret_cast<const char*>(data), size);
  if (!retarget::is_openface_header(text.substr(0, text.find('\n'))))
    text = "frame, face_id, timestamp, confidence, success, pose_Rx, AU01_r, AU12_c\n" + text;
  fuzz::expect_clean([&] {
    retarget::Sequence s = retarget::parse_openface(text, "fuzz.csv", options);
    retarget::apply_scale(s, retarget::kAutoScale);
    if (s.num_frames() > 0) retarget::write_sequence(s, fuzz::scratch_dir() + "/out.csv");
  });
  return 0;
}
