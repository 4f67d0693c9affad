#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "base/sha256.h"

namespace {
std::string sha(const std::string& s) {
  rigmap::Sha256 h;
  h.update(s.data(), s.size());
  return h.hex_digest();
}
}  // namespace

// FIPS 180-4 / NIST example vectors.
TEST(Sha256, MatchesTheStandardsVectors) {
  EXPECT_EQ(sha(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(sha(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, ChunkingDoesNotMatter) {
  const std::string s(1000, 'x');
  rigmap::Sha256 h;
  for (size_t i = 0; i < s.size(); i += 7)
    h.update(s.data() + i, std::min<size_t>(7, s.size() - i));
  EXPECT_EQ(h.hex_digest(), sha(s));
}

TEST(Sha256, HashesFiles) {
  const std::string path = std::string(RIGMAP_TEST_OUTPUT) + "/sha256_input.txt";
  std::system(("mkdir -p '" + std::string(RIGMAP_TEST_OUTPUT) + "'").c_str());
  std::FILE* f = std::fopen(path.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  std::fputs("abc", f);
  std::fclose(f);
  EXPECT_EQ(rigmap::sha256_file(path), sha("abc"));
  EXPECT_THROW(rigmap::sha256_file(path + ".missing"), std::runtime_error);
}
