#pragma once
// Reading an SVG back in a test: tests/data/svg_summary.py parses it with Python's XML parser
// (a malformed file fails) and summarises it as JSON (element counts, texts, embedded images).

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace svg_test {

// The python3 to run: /usr/bin/python3, else the one CMake found; "" when there is none.
inline std::string python() {
  for (const char* p : {"/usr/bin/python3", RIGMAP_PYTHON}) {
    if (std::filesystem::exists(p)) return p;
  }
  return "";
}

// The summary of the SVG at `path`; `error` holds the parser's message when it fails (the
// summary is then null).
inline nlohmann::json summary(const std::string& path, std::string& error) {
  const std::string command =
      "'" + python() + "' '" RIGMAP_TEST_DATA "/svg_summary.py' '" + path + "' 2>&1";
  std::string out;
  std::FILE* p = popen(command.c_str(), "r");
  if (!p) return nullptr;
  char buf[4096];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  const int status = pclose(p);
  if (status != 0) {
    error = out;
    return nullptr;
  }
  return nlohmann::json::parse(out, nullptr, false);
}

}  // namespace svg_test
