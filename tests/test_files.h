#pragma once
// Files in tests: the output folder, reading and writing whole files, the atomic writer's
// temporaries. No library headers, so that every test area (base too) can use them.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

inline std::string test_output(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(RIGMAP_TEST_OUTPUT) / "sequence";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}
inline std::string detail_read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}
inline void write_text(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}
// The atomic writer's temporaries of `path` in its directory (".<stem>.tmp-<random><ext>").
inline int leftover_temporaries(const std::string& path) {
  const std::filesystem::path p(path);
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(p.parent_path())) {
    if (e.path().filename().string().rfind("." + p.stem().string() + ".tmp-", 0) == 0) ++n;
  }
  return n;
}
