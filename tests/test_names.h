#pragma once
// Names for parameterized test cases (INSTANTIATE_TEST_SUITE_P's fourth argument), so that a case
// reads as its input ("empty_csv") instead of GoogleTest's byte dump of the parameter.
#include <gtest/gtest.h>

#include <cctype>
#include <string>

namespace test_names {

// `text` with every character GoogleTest does not allow in a name turned into '_'.
inline std::string identifier(std::string text) {
  for (char& c : text)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return text;
}

// The generator for a parameter whose member `file` (or any callable) names the case.
template <class Param, class Name>
auto by(Name name) {
  return
      [name](const ::testing::TestParamInfo<Param>& info) { return identifier(name(info.param)); };
}

}  // namespace test_names
