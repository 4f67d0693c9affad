#pragma once
// Helpers shared by the libFuzzer targets: a private scratch folder (in $TMPDIR, else /dev/shm,
// else /tmp) for readers that only take a path, and the rule every target enforces: a reader
// either returns or throws rigmap::InputError (retarget::, rig:: and cli::UsageError alias it).
// Anything else that escapes (std::bad_alloc from a hostile size, std::out_of_range, a JSON library
// exception) is reported as a finding by aborting, so libFuzzer saves the input.

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>

#include "base/error.h"

namespace fuzz {

inline const std::string& scratch_dir() {
  // Never destroyed (the exit handler that removes the folder runs after static destructors).
  static const std::string* dir = [] {
    namespace fs = std::filesystem;
    std::string base;
    if (const char* t = std::getenv("TMPDIR"); t && *t)
      base = t;
    else if (fs::is_directory("/dev/shm"))
      base = "/dev/shm";
    else
      base = "/tmp";
    auto* d = new std::string(base + "/rigmap-fuzz-" + std::to_string(::getpid()));
    fs::create_directories(*d);
    std::atexit([] {
      std::error_code ec;
      fs::remove_all(scratch_dir(), ec);
    });
    return d;
  }();
  return *dir;
}

// Writes `size` bytes to scratch_dir()/name and returns the path.
inline std::string write_file(const std::string& name, const uint8_t* data, size_t size) {
  const std::string path = scratch_dir() + "/" + name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) {
    std::fprintf(stderr, "fuzz: cannot write %s\n", path.c_str());
    std::abort();
  }
  return path;
}

[[noreturn]] inline void unexpected(const char* what) {
  std::fprintf(stderr, "fuzz: the reader let an unexpected exception escape: %s\n", what);
  std::abort();
}

}  // namespace fuzz

namespace fuzz {

// Runs `body`: returning, or throwing one of the documented input errors, is fine; anything else
// aborts (a finding).
template <typename F>
void expect_clean(F&& body) {
  try {
    body();
  } catch (const rigmap::InputError&) {  // retarget::, rig:: and cli::UsageError are this one
  } catch (const std::exception& e) {
    unexpected(e.what());
  } catch (...) {
    unexpected("(not a std::exception)");
  }
}

}  // namespace fuzz
