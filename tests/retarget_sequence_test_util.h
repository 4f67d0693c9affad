#pragma once
// Helpers shared by the sequence tests: catching an InputError and looking at what it names.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "base/error.h"

struct CaughtError {
  bool thrown = false;
  std::string file, message;
  int line = 0, column = 0;
};

template <class F>
CaughtError catch_input_error(F&& f) {
  CaughtError c;
  try {
    f();
  } catch (const rigmap::InputError& e) {
    c.thrown = true;
    c.file = e.file();
    c.line = e.line();
    c.column = e.column();
    c.message = e.what();
  }
  return c;
}

inline std::string seq_data(const std::string& name) {
  return std::string(RIGMAP_TEST_DATA) + "/sequence/" + name;
}
inline std::string shared_data(const std::string& rel) {
  return std::string(RIGMAP_SHARED_DATA) + "/" + rel;
}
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
