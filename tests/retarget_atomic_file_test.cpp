// The one atomic writer: unique temporaries, whole files, nothing left behind, even when two
// processes write the same output at once.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "retarget_sequence_test_util.h"
#include "rigmap/atomic_file.h"
#include "rigmap/error.h"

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
