// The one atomic writer: unique temporaries, whole files, nothing left behind, even when two
// processes write the same output at once, or when a signal ends the writer.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "base/atomic_file.h"
#include "base/error.h"
#include "test_files.h"

namespace fs = std::filesystem;

namespace {

// The content one writer puts in the file: `lines` lines naming the writer, so that a file mixed
// from two writers, or cut short, is told apart from a whole one.
std::string content_of(char writer, int lines) {
  std::string s;
  for (int i = 0; i < lines; ++i) s += std::string(60, writer) + "\n";
  return s;
}

}  // namespace

TEST(AtomicFile, TemporaryKeepsTheExtensionAndIsUniquePerWriter) {
  const std::string path = test_output("unique.png");
  rigmap::AtomicFile a(path, rigmap::AtomicFile::Writer::kExternal);
  rigmap::AtomicFile b(path, rigmap::AtomicFile::Writer::kExternal);
  EXPECT_NE(a.temporary_path(), b.temporary_path());
  EXPECT_EQ(fs::path(a.temporary_path()).extension(), ".png");
  EXPECT_TRUE(fs::exists(a.temporary_path()));
  EXPECT_EQ(leftover_temporaries(path), 2);
}

TEST(AtomicFile, TwoProcessesWritingTheSameOutputLeaveOneWholeFileAndNoTemporaries) {
  const std::string path = test_output("contended.txt");
  fs::remove(path);
  constexpr int kLines = 20000;  // about 1.2 MB, so that the two writes overlap in time
  constexpr int kRounds = 20;
  pid_t children[2];
  for (int c = 0; c < 2; ++c) {
    children[c] = ::fork();
    ASSERT_GE(children[c], 0);
    if (children[c] == 0) {
      const std::string text = content_of(c == 0 ? 'a' : 'b', kLines);
      int status = 0;
      for (int r = 0; r < kRounds; ++r) {
        try {
          rigmap::write_file_atomically(path, [&](std::ostream& out) { out << text; });
        } catch (...) {
          status = 1;
        }
      }
      ::_exit(status);
    }
  }
  for (pid_t child : children) {
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "a writer failed";
  }
  const std::string text = detail_read(path);
  EXPECT_TRUE(text == content_of('a', kLines) || text == content_of('b', kLines))
      << "the file is not one writer's whole content (" << text.size() << " bytes)";
  EXPECT_EQ(leftover_temporaries(path), 0);
}

TEST(AtomicFile, AWrongDestinationIsBadInput) {
  EXPECT_THROW(rigmap::AtomicFile(test_output("no/such/dir/x.txt")), rigmap::InputError);
  EXPECT_THROW(rigmap::AtomicFile(""), rigmap::InputError);
  EXPECT_THROW(rigmap::AtomicFile(RIGMAP_TEST_OUTPUT), rigmap::InputError);
}

namespace {

// A child that opens `open` AtomicFiles for `path` (and commits none), says so on a pipe and
// waits for a signal; with `handler`, remove_temporaries_on_termination() was called first.
// Returns how the child ended and how many temporaries it left.
struct Terminated {
  int signal = 0;
  int leftover = -1;
};
Terminated terminate_writer(const std::string& path, int open, bool handler, int sig) {
  int ready[2];
  if (::pipe(ready) != 0) return {};
  const pid_t child = ::fork();
  if (child == 0) {
    ::close(ready[0]);
    if (handler) rigmap::remove_temporaries_on_termination();
    std::vector<std::unique_ptr<rigmap::AtomicFile>> files;
    for (int i = 0; i < open; ++i) {
      files.push_back(std::make_unique<rigmap::AtomicFile>(path));
      files.back()->stream() << "part of a file";
    }
    char c = 'r';
    if (::write(ready[1], &c, 1) != 1) ::_exit(2);
    for (;;) ::pause();
  }
  ::close(ready[1]);
  char c = 0;
  Terminated t;
  if (child < 0 || ::read(ready[0], &c, 1) != 1) return t;
  ::close(ready[0]);
  ::kill(child, sig);
  int status = 0;
  ::waitpid(child, &status, 0);
  t.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
  t.leftover = leftover_temporaries(path);
  return t;
}

}  // namespace

TEST(AtomicFile, TerminationSignalsRemoveTheTemporariesNotYetCommitted) {
  for (int sig : {SIGTERM, SIGINT, SIGHUP}) {
    const std::string path = test_output("terminated.png");
    fs::remove(path);
    const Terminated t = terminate_writer(path, 3, true, sig);
    EXPECT_EQ(t.signal, sig) << "the process ends as the signal says";
    EXPECT_EQ(t.leftover, 0) << "signal " << sig;
    EXPECT_FALSE(fs::exists(path));
  }
}

TEST(AtomicFile, WithoutTheHandlerATerminatedWriterLeavesItsTemporaries) {
  // What the handler is for: the same child without it leaves its three temporaries.
  const std::string path = test_output("terminated-unhandled.png");
  const Terminated t = terminate_writer(path, 3, false, SIGTERM);
  EXPECT_EQ(t.signal, SIGTERM);
  EXPECT_EQ(t.leftover, 3);
  for (const auto& e : fs::directory_iterator(fs::path(path).parent_path())) {
    if (e.path().filename().string().rfind(".terminated-unhandled.tmp-", 0) == 0)
      fs::remove(e.path());
  }
}

namespace {

std::vector<std::string> folder_entries(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

void write_text(const fs::path& path, const std::string& text) { std::ofstream(path) << text; }

}  // namespace

TEST(ReplaceFolder, TheNewFolderTakesTheNameAndTheOldOneIsGone) {
  const fs::path parent = fs::path(test_output("replace-folder")) / "ok";
  fs::remove_all(parent);
  fs::create_directories(parent / "frames");
  write_text(parent / "frames" / "old.png", "old");
  rigmap::replace_folder_atomically((parent / "frames").string(), [](const std::string& fresh) {
    EXPECT_TRUE(fs::is_directory(fresh));
    EXPECT_NE(fs::path(fresh).filename().string(), "frames");
    write_text(fs::path(fresh) / "new.png", "new");
  });
  EXPECT_EQ(folder_entries(parent / "frames"), std::vector<std::string>{"new.png"});
  EXPECT_EQ(folder_entries(parent), std::vector<std::string>{"frames"}) << "nothing left beside it";
  // A target that does not exist yet is created by the same step.
  rigmap::replace_folder_atomically((parent / "fresh").string(), [](const std::string& fresh) {
    write_text(fs::path(fresh) / "a.png", "a");
  });
  EXPECT_EQ(folder_entries(parent / "fresh"), std::vector<std::string>{"a.png"});
}

TEST(ReplaceFolder, AFailingFillLeavesTheOldFolderUntouchedAndNoTemporary) {
  const fs::path parent = fs::path(test_output("replace-folder")) / "failing";
  fs::remove_all(parent);
  fs::create_directories(parent / "frames");
  write_text(parent / "frames" / "old.png", "old");
  EXPECT_THROW(rigmap::replace_folder_atomically((parent / "frames").string(),
                                                 [](const std::string& fresh) {
                                                   write_text(fs::path(fresh) / "half.png", "half");
                                                   throw rigmap::StageError("the writer failed");
                                                 }),
               rigmap::StageError);
  EXPECT_EQ(folder_entries(parent / "frames"), std::vector<std::string>{"old.png"});
  EXPECT_EQ(folder_entries(parent), std::vector<std::string>{"frames"});
}
