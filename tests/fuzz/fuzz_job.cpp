// libFuzzer target: job files (pipeline::read_job, path only: the input is written to a scratch
// folder that also holds a small sequence and examples file, so that paths in a job can resolve).
#include <cstddef>
#include <cstdint>
#include <fstream>

#include "fuzz_util.h"
#include "pipeline/job.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const bool ready = [] {
    std::ofstream(fuzz::scratch_dir() + "/take.csv") << "frame,jawOpen\n0,0.5\n1,0.25\n";
    std::ofstream(fuzz::scratch_dir() + "/examples.csv") << "frame,jawOpen\n0,0.5\n";
    return true;
  }();
  (void)ready;
  const std::string path = fuzz::write_file("job.json", data, size);
  fuzz::expect_clean([&] { (void)pipeline::read_job(path); });
  return 0;
}
