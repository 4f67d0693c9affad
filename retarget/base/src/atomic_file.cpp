#include "rigmap/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <random>

#include "rigmap/error.h"

namespace rigmap {

namespace fs = std::filesystem;

namespace {

std::string random_suffix() {
  static thread_local std::mt19937_64 rng{std::random_device{}() ^
                                          (static_cast<std::uint64_t>(::getpid()) << 32)};
  static const char* digits = "0123456789abcdefghijklmnopqrstuvwxyz";
  std::string s;
  for (int i = 0; i < 10; ++i) s += digits[rng() % 36];
  return s;
}

}  // namespace

AtomicFile::AtomicFile(std::string path, Writer writer) : path_(std::move(path)), writer_(writer) {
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
  // O_EXCL makes the name ours alone even when another process picks the same suffix.
  int open_errno = 0;
  for (int attempt = 0; attempt < 16 && temp_.empty(); ++attempt) {
    const fs::path temp =
        dir / ("." + dest.stem().string() + ".tmp-" + random_suffix() + dest.extension().string());
    const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0) {
      open_errno = errno;
      if (open_errno == EEXIST) continue;
      break;
    }
    ::close(fd);
    temp_ = temp.string();
  }
  if (temp_.empty()) {
    // The folder exists but refuses the file (read-only, no permission, full): a failed write
    // (exit 3), not bad input.
    throw StageError(path_ + ": cannot write: cannot create a file in '" + dir.string() + "'" +
                     (open_errno ? ": " + std::string(std::strerror(open_errno)) : ""));
  }
  if (writer_ == Writer::kStream) {
    out_.open(temp_, std::ios::binary | std::ios::trunc);
    if (!out_.is_open()) {
      fs::remove(temp_, ec);
      temp_.clear();
      throw StageError(path_ + ": cannot write: cannot open a file in '" + dir.string() + "'");
    }
  }
}

AtomicFile::~AtomicFile() {
  if (committed_ || temp_.empty()) return;
  if (out_.is_open()) out_.close();
  std::error_code ec;
  fs::remove(temp_, ec);
}

void AtomicFile::commit() {
  std::error_code ec;
  if (writer_ == Writer::kStream) {
    out_.flush();
    const bool good = static_cast<bool>(out_);
    out_.close();
    if (!good || out_.fail()) {
      fs::remove(temp_, ec);
      temp_.clear();
      throw StageError(path_ + ": writing failed (disk full or I/O error)");
    }
  }
  fs::rename(temp_, path_, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(temp_, ignored);
    temp_.clear();
    throw StageError(path_ + ": cannot rename the finished file into place: " + ec.message());
  }
  committed_ = true;
}

void write_file_atomically(const std::string& path,
                           const std::function<void(std::ostream&)>& write) {
  AtomicFile file(path);
  write(file.stream());
  file.commit();
}

}  // namespace rigmap
