#include "base/atomic_file.h"

#include <fcntl.h>
#include <stdio.h>  // renameat2, RENAME_EXCHANGE (glibc)
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <random>

#include "base/error.h"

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

// The temporaries not yet committed, where a signal handler can read them: fixed slots, each a
// path and a state (0 free, 1 being filled, 2 holds a path), no allocation, no lock.
constexpr int kLiveSlots = 256;
constexpr size_t kLivePathMax = 4096;
// Every member initialized, so the table is constant-initialized (zeros in .bss): no code runs at
// start-up to fill it, which would touch its 1 MB page by page in every process.
struct LiveTemporary {
  std::atomic<int> state{0};
  char path[kLivePathMax] = {};
};
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler needs lock-free atomics");
LiveTemporary g_live[kLiveSlots];

int track_temporary(const std::string& path) {
  if (path.size() >= kLivePathMax) return -1;
  for (int i = 0; i < kLiveSlots; ++i) {
    int expected = 0;
    if (g_live[i].state.compare_exchange_strong(expected, 1)) {
      std::memcpy(g_live[i].path, path.c_str(), path.size() + 1);
      g_live[i].state.store(2);
      return i;
    }
  }
  return -1;  // more than kLiveSlots at once: this one is not removed on a signal
}

// Called after the temporary was renamed or removed: a handler that still unlinks the old name
// finds nothing (names are unique and never reused while tracked).
void untrack_temporary(int slot) {
  if (slot >= 0) g_live[slot].state.store(0);
}

extern "C" void remove_live_temporaries(int sig) {
  for (LiveTemporary& t : g_live) {
    if (t.state.load() == 2) ::unlink(t.path);
  }
  std::signal(sig, SIG_DFL);
  std::raise(sig);  // delivered when the handler returns: the process ends as the signal says
}

}  // namespace

void remove_temporaries_on_termination() {
  for (int sig : {SIGTERM, SIGINT, SIGHUP}) {
    struct sigaction old {};
    if (::sigaction(sig, nullptr, &old) != 0 || old.sa_handler != SIG_DFL) continue;
    struct sigaction action {};
    action.sa_handler = remove_live_temporaries;
    sigemptyset(&action.sa_mask);
    ::sigaction(sig, &action, nullptr);
  }
}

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
    live_slot_ = track_temporary(temp_);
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
      untrack_temporary(live_slot_);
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
  untrack_temporary(live_slot_);
}

void AtomicFile::commit() {
  std::error_code ec;
  if (writer_ == Writer::kStream) {
    out_.flush();
    const bool good = static_cast<bool>(out_);
    out_.close();
    if (!good || out_.fail()) {
      fs::remove(temp_, ec);
      untrack_temporary(live_slot_);
      temp_.clear();
      throw StageError(path_ + ": writing failed (disk full or I/O error)");
    }
  }
  fs::rename(temp_, path_, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(temp_, ignored);
    untrack_temporary(live_slot_);
    temp_.clear();
    throw StageError(path_ + ": cannot rename the finished file into place: " + ec.message());
  }
  untrack_temporary(live_slot_);
  committed_ = true;
}

void write_file_atomically(const std::string& path,
                           const std::function<void(std::ostream&)>& write) {
  AtomicFile file(path);
  write(file.stream());
  file.commit();
}

namespace {

// ".<name>.<tag>-<random>" beside `target`.
std::string sibling_name(const fs::path& target, const char* tag) {
  static thread_local std::random_device random;
  return (target.parent_path() /
          ("." + target.filename().string() + "." + tag + "-" + std::to_string(random())))
      .string();
}

// A fresh hidden folder beside `target`, created here (exclusively).
std::string create_sibling_folder(const fs::path& target) {
  for (int attempt = 0; attempt < 100; ++attempt) {
    const std::string path = sibling_name(target, "new");
    std::error_code error;
    if (fs::create_directory(path, error)) return path;
    if (error) {
      throw StageError(target.string() + ": cannot create a folder beside it: " + error.message());
    }
  }
  throw StageError(target.string() + ": cannot find a free temporary name beside it");
}

}  // namespace

void replace_folder_atomically(const std::string& target_path,
                               const std::function<void(const std::string& fresh)>& fill) {
  fs::path target(target_path);
  if (target.filename().empty()) target = target.parent_path();  // "dir/" names "dir"
  const fs::path parent = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  target = parent / target.filename();
  const std::string fresh = create_sibling_folder(target);
  std::error_code error;
  try {
    fill(fresh);
  } catch (...) {
    fs::remove_all(fresh, error);
    throw;
  }
  if (!fs::exists(target, error)) {
    if (std::rename(fresh.c_str(), target.c_str()) != 0) {
      const std::string why = std::strerror(errno);
      fs::remove_all(fresh, error);
      throw StageError("cannot rename " + fresh + " to " + target.string() + ": " + why);
    }
    return;
  }
  if (renameat2(AT_FDCWD, fresh.c_str(), AT_FDCWD, target.c_str(), RENAME_EXCHANGE) == 0) {
    fs::remove_all(fresh, error);  // now the old folder
    return;
  }
  // No exchange on this file system: the old folder steps aside, the new one takes its name.
  const std::string aside = sibling_name(target, "old");
  if (std::rename(target.c_str(), aside.c_str()) != 0 ||
      std::rename(fresh.c_str(), target.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    if (!fs::exists(target, error)) std::rename(aside.c_str(), target.c_str());
    fs::remove_all(fresh, error);
    throw StageError("cannot replace " + target.string() + ": " + why);
  }
  fs::remove_all(aside, error);
}

}  // namespace rigmap
