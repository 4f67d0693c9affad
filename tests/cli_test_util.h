#pragma once
// Running the built `rigmap` executable from a test, as a user would.

#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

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

// The whole content of a file (empty when it cannot be read).
inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs a shell command line and returns its exit status and output (stdout and stderr).
inline RunResult shell(const std::string& command_line) {
  RunResult r;
  const std::string command = command_line + " 2>&1";
  std::FILE* p = popen(command.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.output.append(buf, n);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

// Runs `rigmap ARGS` (ARGS as a shell would split them) and returns its exit status and output.
inline RunResult rigmap(const std::string& args) {
  return shell(std::string("'") + RIGMAP_EXE + "' " + args);
}

struct ChildResult {
  int exit_code = -1;  // -1 when it did not exit normally
  int signal = 0;      // the signal that ended it, if one did
  std::string output;  // stdout and stderr together
  double seconds = 0;
  long peak_rss_kb = 0;  // the child's peak resident memory (wait4's rusage)
};

// Runs argv (argv[0] a path or a name on PATH) in a child with stdout+stderr to `log`.
// kill_after > 0: SIGKILL after that many seconds if it is still running.
inline ChildResult run_child(const std::vector<std::string>& argv, const std::string& log,
                             double kill_after = 0) {
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    if (!std::freopen(log.c_str(), "w", stdout)) _exit(126);
    dup2(fileno(stdout), 2);
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execvp(args[0], args.data());
    _exit(127);
  }
  ChildResult r;
  int status = 0;
  rusage usage{};
  if (kill_after > 0) {
    const auto deadline = t0 + std::chrono::duration<double>(kill_after);
    while (wait4(pid, &status, WNOHANG, &usage) == 0) {
      if (std::chrono::steady_clock::now() >= deadline) {
        kill(pid, SIGKILL);
        wait4(pid, &status, 0, &usage);
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  } else {
    wait4(pid, &status, 0, &usage);
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.peak_rss_kb = usage.ru_maxrss;
  if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
  std::ifstream in(log, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  r.output = ss.str();
  return r;
}

}  // namespace cli_test
