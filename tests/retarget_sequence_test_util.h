#pragma once
// Helpers shared by the sequence tests: catching an InputError and looking at what it names.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "base/error.h"
#include "test_files.h"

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
