// The fuzz targets without libFuzzer: runs LLVMFuzzerTestOneInput once on each input file given
// (a folder: each file in it, in name order), as OSS-Fuzz's replay does. Built with any compiler
// (tests/fuzz/CMakeLists.txt, RIGMAP_FUZZ_REPLAY), so that the sanitizer build replays the seed
// corpora and every saved finding under ASan + UBSan in CI (`ctest -R FuzzReplay`); a reader that
// lets an unexpected exception escape aborts there as it does under the fuzzer.
//   fuzz_csv [-flag=value]... FILE|FOLDER...   (libFuzzer's flags, such as -runs=0, are ignored)
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  std::vector<fs::path> inputs;
  for (int i = 1; i < argc; ++i) {
    if (argv[i][0] == '-') continue;  // a libFuzzer flag: the same command line works for both
    const fs::path arg(argv[i]);
    if (fs::is_directory(arg)) {
      std::vector<fs::path> files;
      for (const auto& entry : fs::directory_iterator(arg))
        if (entry.is_regular_file()) files.push_back(entry.path());
      std::sort(files.begin(), files.end());
      inputs.insert(inputs.end(), files.begin(), files.end());
    } else if (fs::is_regular_file(arg)) {
      inputs.push_back(arg);
    } else {
      std::fprintf(stderr, "%s: no such file or folder: %s\n", argv[0], argv[i]);
      return 2;
    }
  }
  if (inputs.empty()) {
    std::fprintf(stderr, "usage: %s FILE|FOLDER... (no inputs given)\n", argv[0]);
    return 2;
  }
  for (const fs::path& path : inputs) {
    std::ifstream in(path, std::ios::binary);
    const std::vector<char> bytes{std::istreambuf_iterator<char>(in),
                                  std::istreambuf_iterator<char>()};
    if (!in.eof() && in.fail()) {
      std::fprintf(stderr, "%s: cannot read %s\n", argv[0], path.c_str());
      return 2;
    }
    // One byte more than the input, so that an empty input still has a valid pointer.
    std::vector<uint8_t> data(bytes.size() + 1, 0);
    std::copy(bytes.begin(), bytes.end(), data.begin());
    LLVMFuzzerTestOneInput(data.data(), bytes.size());
  }
  std::printf("%s: %zu inputs replayed, all clean\n", argv[0], inputs.size());
  return 0;
}
