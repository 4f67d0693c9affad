#include "retarget/atomic_file.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <random>
#include <stdexcept>
#include <system_error>

#include "retarget/error.h"

namespace retarget {

namespace fs = std::filesystem;

namespace {

std::string random_suffix() {
  static thread_local std::mt19937_64 rng{std::random_device{}()};
  static const char* digits = "0123456789abcdefghijklmnopqrstuvwxyz";
  std::string s;
  for (int i = 0; i < 10; ++i) s += digits[rng() % 36];
  return s;
}

}  // namespace

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
  std::error_code ec;
  const fs::path dest(path_);
  if (path_.empty()) throw InputError("", 0, 0, "output path is empty");
  if (fs::is_directory(dest, ec)) {
    throw InputError(path_, 0, 0, "cannot write: this is a directory, expected a file name");
  }
  fs::path dir = dest.parent_path();
  if (dir.empty()) dir = ".";
  if (!fs::is_directory(dir, ec)) {
    throw InputError(path_, 0, 0, "cannot write: directory '" + dir.string() + "' does not exist");
  }
  int open_errno = 0;
  for (int attempt = 0; attempt < 16; ++attempt) {
    const fs::path temp = dir / ("." + dest.filename().string() + ".tmp-" + random_suffix());
    if (fs::exists(temp, ec)) continue;
    temp_ = temp.string();
    errno = 0;
    out_.open(temp_, std::ios::binary | std::ios::trunc);
    open_errno = errno;
    break;
  }
  if (!out_.is_open()) {
    temp_.clear();
    // The folder exists but refuses the file (read-only, no permission, full): a failed write
    // (exit 3), not bad input.
    throw std::runtime_error(path_ + ": cannot write: cannot create a file in '" + dir.string() +
                             "'" +
                             (open_errno ? ": " + std::string(std::strerror(open_errno)) : ""));
  }
}

AtomicFile::~AtomicFile() {
  if (committed_ || temp_.empty()) return;
  if (out_.is_open()) out_.close();
  std::error_code ec;
  fs::remove(temp_, ec);
}

void AtomicFile::commit() {
  out_.flush();
  const bool good = static_cast<bool>(out_);
  out_.close();
  std::error_code ec;
  if (!good || out_.fail()) {
    fs::remove(temp_, ec);
    temp_.clear();
    throw std::runtime_error(path_ + ": writing failed (disk full or I/O error)");
  }
  fs::rename(temp_, path_, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(temp_, ignored);
    temp_.clear();
    throw std::runtime_error(path_ +
                             ": cannot rename the finished file into place: " + ec.message());
  }
  committed_ = true;
}

void write_file_atomically(const std::string& path,
                           const std::function<void(std::ostream&)>& write) {
  AtomicFile file(path);
  write(file.stream());
  file.commit();
}

}  // namespace retarget
