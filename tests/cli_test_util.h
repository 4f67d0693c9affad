#pragma once
// Running the built `rigmap` executable from a test, as a user would.

#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace cli_test {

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
