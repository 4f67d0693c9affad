// Limits of the sequence readers and of retargeting: more than 4096 channels refused, a
// 1,000,000-frame CSV read + retargeted (linear method) + written with bounded memory (the child's
// peak RSS from wait4), and numerical trouble (constant or duplicate frames, identical labels,
// values near overflow) that must end in finite output or a clear error, never NaN on disk.

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "cli_test_util.h"
#include "sequence/anim.h"
#include "sequence/csv.h"
#include "sequence/error.h"
#include "sequence/livelinkface.h"
#include "sequence/sequence_io.h"

namespace fs = std::filesystem;

namespace {

std::string out_dir() {
  const std::string d = std::string(RIGMAP_TEST_OUTPUT) + "/retarget_limits";
  fs::create_directories(d);
  return d;
}

template <typename F>
std::string input_error(F&& f) {
  try {
    f();
  } catch (const retarget::InputError& e) {
    return e.what();
  }
  return "";
}

using Child = cli_test::ChildResult;
using cli_test::run_child;

std::string header(int channels, const std::string& prefix) {
  std::string h;
  for (int c = 0; c < channels; ++c) h += "," + prefix + std::to_string(c);
  return h;
}

}  // namespace

TEST(RetargetLimits, MoreThan4096ChannelsAreRefused) {
  std::string e =
      input_error([] { retarget::parse_csv("frame" + header(5000, "c") + "\n", "wide.csv"); });
  EXPECT_NE(e.find("4096"), std::string::npos) << e;
  EXPECT_NE(e.find("5000"), std::string::npos) << e;
  e = input_error([] {
    retarget::parse_livelinkface("Timecode,BlendShapeCount" + header(4097, "S") + "\n",
                                 "wide_llf.csv");
  });
  EXPECT_NE(e.find("4096"), std::string::npos) << e;
  std::string anim = "animVersion 1.1;\ntimeUnit film;\n";
  for (int c = 0; c < 4097; ++c) {
    anim += "anim a" + std::to_string(c) + " a" + std::to_string(c) + " n 0 0 0;\n";
    anim +=
        "animData {\n input time;\n output unitless;\n keys {\n 1 0 linear linear 1 0 0;\n }\n}\n";
  }
  e = input_error(
      [&] { retarget::anim_to_sequence(retarget::parse_anim(anim, "wide.anim"), "wide.anim"); });
  EXPECT_NE(e.find("4096"), std::string::npos) << e;
  // The limit itself is allowed.
  std::string row = "0";
  for (int c = 0; c < 4096; ++c) row += ",0";
  EXPECT_EQ(
      retarget::parse_csv("frame" + header(4096, "c") + "\n" + row + "\n", "ok.csv").num_channels(),
      4096);
}

TEST(RetargetLimits, AnimKeyRangesBeyondWhatASequenceHoldsAreRefused) {
  // Two keys 10^9 frames apart on 2 curves, and a key time near the double range: refused, not
  // sampled into gigabytes (or cast out of the int64 range).
  const std::string curve =
      "anim a a n 0 0 0;\nanimData {\n input time;\n output unitless;\n keys {\n"
      " 0 0 linear linear 1 0 0;\n KEY 1 linear linear 1 0 0;\n }\n}\n";
  for (const char* last : {"1000000000", "1e300"}) {
    std::string text = "animVersion 1.1;\ntimeUnit film;\n" + curve;
    text.replace(text.find("KEY"), 3, last);
    const std::string e = input_error(
        [&] { retarget::anim_to_sequence(retarget::parse_anim(text, "x.anim"), "x.anim"); });
    EXPECT_NE(e, "") << last;
  }
}

// 1,000,000 frames x 4 channels (~40 MB of CSV) read, retargeted with rls-none-linear and written
// as CSV: the child's peak RSS stays under 2 GB and grows no faster than the input (compared with
// a 250,000-frame run).
TEST(RetargetLimits, MillionFrameCsvWithBoundedMemory) {
  const std::string d = out_dir();
  auto make = [&](int frames) {
    const std::string p = d + "/big" + std::to_string(frames) + ".csv";
    FILE* f = std::fopen(p.c_str(), "w");
    std::fprintf(f, "frame,a,b,c,e\n");
    for (int i = 0; i < frames; ++i) {
      const double t = i * 0.001;
      std::fprintf(f, "%d,%.6f,%.6f,%.6f,%.6f\n", i, std::sin(t), std::cos(1.3 * t),
                   0.5 + 0.5 * std::sin(0.7 * t), std::fmod(t, 1.0));
    }
    std::fclose(f);
    return p;
  };
  std::ofstream(d + "/big_ex.csv")
      << "frame,p,q\n0,0,1\n1000,0.5,0.2\n5000,1,0\n20000,0.25,0.75\n100000,0.1,0.9\n"
         "200000,0.8,0.3\n";
  long rss[2] = {0, 0};
  const int sizes[2] = {250000, 1000000};
  for (int k = 0; k < 2; ++k) {
    const std::string src = make(sizes[k]);
    const std::string out = d + "/big_out" + std::to_string(sizes[k]) + ".csv";
    const Child c =
        run_child({RIGMAP_EXE, "-q", "retarget", "--source", src, "--examples", d + "/big_ex.csv",
                   "-o", out, "--kernel", "linear", "--regularizer", "none"},
                  d + "/big.log");
    ASSERT_EQ(c.exit_code, 0) << c.output;
    rss[k] = c.peak_rss_kb;
    std::printf("%d frames: peak RSS %.1f MB\n", sizes[k], c.peak_rss_kb / 1024.0);
    // Every frame written, every value finite (the reader refuses NaN and infinity).
    const retarget::Sequence s = retarget::read_sequence(out);
    EXPECT_EQ(s.num_frames(), sizes[k]);
    EXPECT_EQ(s.num_channels(), 2);
    EXPECT_TRUE(s.values.allFinite());
    fs::remove(src);
    fs::remove(out);
  }
  EXPECT_LT(rss[1], 2L * 1024 * 1024) << "peak RSS of the 1,000,000-frame run, KB";
  EXPECT_LT(rss[1], 5 * rss[0]) << "memory grows faster than linearly: " << rss[0] << " KB -> "
                                << rss[1] << " KB for 4x the frames";
}

namespace {

// Retargets `source` with `examples` by `method` (solver-regularizer-kernel): either it works and
// the output holds only finite numbers, or it fails with a message (exit 2 or 3), leaving no file.
void expect_finite_or_clear_error(const std::string& name, const std::string& source,
                                  const std::string& examples, const std::string& method) {
  const std::string d = out_dir();
  const std::string src = d + "/" + name + "_src.csv", ex = d + "/" + name + "_ex.csv";
  std::ofstream(src) << source;
  std::ofstream(ex) << examples;
  const std::string out = d + "/" + name + "_out.csv";
  fs::remove(out);
  std::vector<std::string> argv = {RIGMAP_EXE,   "retarget", "--source", src,
                                   "--examples", ex,         "-o",       out};
  std::stringstream m(method);
  std::string solver, reg, kernel;
  std::getline(m, solver, '-');
  std::getline(m, reg, '-');
  std::getline(m, kernel, '-');
  argv.insert(argv.end(),
              {"--solver", solver, "--regularizer", reg, "--kernel", kernel, "--neighbors", "3"});
  const Child c = run_child(argv, d + "/" + name + ".log");
  SCOPED_TRACE(name + " with " + method + ":\n" + c.output);
  if (c.exit_code == 0) {
    std::ifstream in(out);
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string text = ss.str();
    EXPECT_EQ(text.find("nan"), std::string::npos);
    EXPECT_EQ(text.find("inf"), std::string::npos);
    EXPECT_TRUE(retarget::read_sequence(out).values.allFinite());
  } else {
    // Refused as bad input (2) or as a stage that detected non-finite values (3): either way
    // said, and nothing written.
    EXPECT_TRUE(c.exit_code == 2 || c.exit_code == 3) << c.exit_code;
    EXPECT_NE(c.output.find("rigmap: "), std::string::npos);
    EXPECT_FALSE(fs::exists(out));
  }
}

std::string rows(int n, const std::function<std::string(int)>& row) {
  std::string s;
  for (int i = 0; i < n; ++i) s += std::to_string(i) + "," + row(i) + "\n";
  return s;
}

}  // namespace

TEST(RetargetLimits, NumericalTroubleNeverWritesNaN) {
  const std::string labels = "frame,p\n0,0\n10,0.5\n20,1\n30,0.25\n";
  const std::vector<std::string> methods = {"rls-none-linear", "rls-laplacian-rbf", "rls-lle-rbf",
                                            "svr-lle-rbf", "rls-none-poly"};
  // Every frame the same: zero variance in every channel, a singular covariance.
  const std::string constant = "frame,a,b\n" + rows(40, [](int) { return "0.5,0.5"; });
  // Each frame repeated four times: duplicate points make LLE's local systems singular.
  const std::string duplicates =
      "frame,a,b\n" + rows(40, [](int i) {
        return std::to_string(std::sin(i / 4)) + "," + std::to_string(std::cos(i / 4));
      });
  // Smooth data, but every example label the same value.
  const std::string smooth =
      "frame,a,b\n" + rows(40, [](int i) {
        return std::to_string(std::sin(0.2 * i)) + "," + std::to_string(std::cos(0.3 * i));
      });
  const std::string same_labels = "frame,p\n0,0.7\n10,0.7\n20,0.7\n30,0.7\n";
  // Values near the top of the double range: squares overflow.
  const std::string huge =
      "frame,a,b\n" + rows(40, [](int i) { return std::to_string(i % 3) + "e300,1e-300"; });
  for (const std::string& method : methods) {
    expect_finite_or_clear_error("constant", constant, labels, method);
    expect_finite_or_clear_error("duplicates", duplicates, labels, method);
    expect_finite_or_clear_error("same_labels", smooth, same_labels, method);
    expect_finite_or_clear_error("huge", huge, labels, method);
  }
}

// Values that would overflow inside the fit are bad input: exit 2, naming the file, the channel
// and the frame, and nothing written (not exit 3 from a stage that found NaN afterwards).
TEST(RetargetLimits, OverflowingValuesAreBadInputNamingTheChannel) {
  const std::string d = out_dir();
  const std::string src = d + "/overflow_src.csv", ex = d + "/overflow_ex.csv";
  std::ofstream(src) << "frame,jawOpen,mouthSmileLeft\n" + rows(40, [](int i) {
                          return std::string(i == 17 ? "0.5,1e300" : "0.5,0.25");
                        });
  std::ofstream(ex) << "frame,p\n0,0\n10,0.5\n20,1\n30,0.25\n";
  const std::string out = d + "/overflow_out.csv";
  fs::remove(out);
  for (const char* method : {"linear", "rbf"}) {
    const Child c = run_child(
        {RIGMAP_EXE, "retarget", "--source", src, "--examples", ex, "-o", out, "--kernel", method},
        d + "/overflow.log");
    EXPECT_EQ(c.exit_code, 2) << c.output;
    EXPECT_NE(c.output.find("overflow_src.csv"), std::string::npos) << c.output;
    EXPECT_NE(c.output.find("channel 'mouthSmileLeft', frame 17"), std::string::npos) << c.output;
    EXPECT_FALSE(fs::exists(out));
  }
  // The same in a label: the examples file is named.
  std::ofstream(ex) << "frame,p\n0,0\n10,-1e200\n20,1\n";
  std::ofstream(src) << "frame,jawOpen,mouthSmileLeft\n" +
                            rows(40, [](int) { return std::string("0.5,0.25"); });
  const Child c = run_child({RIGMAP_EXE, "retarget", "--source", src, "--examples", ex, "-o", out},
                            d + "/overflow.log");
  EXPECT_EQ(c.exit_code, 2) << c.output;
  EXPECT_NE(c.output.find("overflow_ex.csv"), std::string::npos) << c.output;
  EXPECT_NE(c.output.find("channel 'p', frame 10"), std::string::npos) << c.output;
}
