#pragma once
// Running the built `rigmap` executable from a test, as a user would.

#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace cli_test {

// True in a build with AddressSanitizer, whose quarantine and shadow memory make resident-memory
// figures say nothing about rigmap's own use (tests that measure memory skip that part).
#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr bool kAddressSanitizer = true;
#else
inline constexpr bool kAddressSanitizer = false;
#endif
#else
inline constexpr bool kAddressSanitizer = false;
#endif

struct RunResult {
  int status = -1;     // exit status, -1 when it did not exit normally
  std::string output;  // stdout and stderr
};

// Runs `rigmap ARGS` (ARGS as a shell would split them) and returns its exit status and output.
inline RunResult rigmap(const std::string& args) {
  RunResult r;
  const std::string command = std::string("'") + RIGMAP_EXE + "' " + args + " 2>&1";
  std::FILE* p = popen(command.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.output.append(buf, n);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

}  // namespace cli_test
