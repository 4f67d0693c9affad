// Faults: write failures (a read-only and a full output folder), outputs that name an input, and
// runs killed with SIGKILL at several moments. Every case runs the real `rigmap` binary in a
// child process and checks what it leaves on disk.
//
// The read-only and full folders are small tmpfs mounts made inside a private mount namespace
// (`unshare -rm`, which needs no privileges where unprivileged user namespaces are enabled, and
// works for root); where that is not possible the read-only case falls back to a folder without
// write permission (not for root) and the full case is skipped with the reason.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cli_test_util.h"

namespace fs = std::filesystem;

using cli_test::slurp;

namespace {

using cli_test::ChildResult;
using cli_test::run_child;

std::string out_dir(const std::string& name) {
  const std::string d = std::string(RIGMAP_TEST_OUTPUT) + "/faults/" + name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// A generic CSV with `frames` rows of `channels` smooth channels.
std::string write_take(const std::string& path, int frames, int channels) {
  std::ofstream f(path);
  f << "frame";
  for (int c = 0; c < channels; ++c) f << ",ch" << c;
  f << "\n";
  for (int i = 0; i < frames; ++i) {
    f << i;
    for (int c = 0; c < channels; ++c) f << "," << 0.5 + 0.5 * std::sin(0.01 * i * (c + 1) + c);
    f << "\n";
  }
  return path;
}

bool have_unshare() {
  return std::system(
             "unshare -rm sh -c 'd=$(mktemp -d) && mount -t tmpfs -o size=64k tmpfs $d' "
             ">/dev/null 2>&1") == 0;
}

// Runs `rigmap ARGS` inside a private mount namespace where `mountpoint` (an existing empty
// folder) is a fresh tmpfs mounted with `mount_options`; the output ends with a line "LEFT:" and
// the names the tmpfs holds after the run. Outside the namespace the folder stays empty.
ChildResult run_on_tmpfs(const std::string& mountpoint, const std::string& mount_options,
                         const std::vector<std::string>& args, const std::string& log) {
  std::vector<std::string> argv = {
      "unshare",
      "-rm",
      "sh",
      "-c",
      "m=$1; o=$2; shift 2; mount -t tmpfs -o \"$o\" tmpfs \"$m\" || exit 99; \"$@\"; rc=$?; "
      "echo LEFT:; ls -A \"$m\"; exit $rc",
      "sh",
      mountpoint,
      mount_options,
      RIGMAP_EXE};
  argv.insert(argv.end(), args.begin(), args.end());
  return run_child(argv, log);
}

std::string after(const std::string& text, const std::string& marker) {
  const size_t p = text.rfind(marker);
  return p == std::string::npos ? "(no marker)" : text.substr(p + marker.size());
}

}  // namespace

TEST(WriteFailure, ReadOnlyFolderIsExit3WithNothingWritten) {
  const std::string d = out_dir("readonly");
  const std::string in = write_take(d + "/take.csv", 50, 3);
  const std::string before = slurp(in);
  if (have_unshare()) {
    const std::string m = d + "/mnt";
    fs::create_directories(m);
    for (const char* out : {"/out.csv", "/out.anim"}) {
      const ChildResult r = run_on_tmpfs(m, "ro", {"convert", in, m + out}, d + "/log.txt");
      EXPECT_EQ(r.exit_code, 3) << r.output;
      EXPECT_NE(r.output.find("out."), std::string::npos) << "the message names the file:\n"
                                                          << r.output;
      EXPECT_NE(r.output.find("ead-only"), std::string::npos) << "and says why:\n" << r.output;
      EXPECT_EQ(after(r.output, "LEFT:"), "\n") << "nothing left in the folder";
    }
  } else if (geteuid() != 0) {
    const std::string ro = d + "/ro";
    fs::create_directories(ro);
    fs::permissions(ro, fs::perms::owner_read | fs::perms::owner_exec);
    const ChildResult r = run_child({RIGMAP_EXE, "convert", in, ro + "/out.csv"}, d + "/log.txt");
    fs::permissions(ro, fs::perms::owner_all);
    EXPECT_EQ(r.exit_code, 3) << r.output;
    EXPECT_TRUE(fs::is_empty(ro));
  } else {
    GTEST_SKIP() << "running as root without mount namespaces: no way to make a read-only folder";
  }
  EXPECT_EQ(slurp(in), before) << "the input is untouched";
}

TEST(WriteFailure, FullFolderIsExit3WithNoPartialFile) {
  if (!have_unshare())
    GTEST_SKIP() << "would mount a 16 KiB tmpfs in a private mount namespace (unshare -rm), "
                    "which this system does not allow";
  const std::string d = out_dir("full");
  // About 300 KB of CSV: far more than the 16 KiB the folder holds.
  const std::string in = write_take(d + "/take.csv", 3000, 6);
  const std::string before = slurp(in);
  const std::string m = d + "/mnt";
  fs::create_directories(m);
  for (const char* out : {"/out.csv", "/out.anim"}) {
    const ChildResult r = run_on_tmpfs(m, "size=16k", {"convert", in, m + out}, d + "/log.txt");
    EXPECT_EQ(r.exit_code, 3) << r.output;
    EXPECT_NE(r.output.find("out."), std::string::npos) << r.output;
    EXPECT_EQ(after(r.output, "LEFT:"), "\n") << "no partial or temporary file left:\n" << r.output;
  }
  // A retarget whose output does not fit: same outcome, and its inputs untouched.
  std::ofstream(d + "/ex.csv") << "frame,p\n0,0\n500,0.5\n1000,1\n2000,0.25\n";
  const std::string ex_before = slurp(d + "/ex.csv");
  const ChildResult r = run_on_tmpfs(m, "size=16k",
                                     {"retarget", "--source", in, "--examples", d + "/ex.csv", "-o",
                                      m + "/p.csv", "--kernel", "linear", "--regularizer", "none"},
                                     d + "/log.txt");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_EQ(after(r.output, "LEFT:"), "\n") << r.output;
  EXPECT_EQ(slurp(in), before);
  EXPECT_EQ(slurp(d + "/ex.csv"), ex_before);
}

TEST(OutputIsInput, Refused) {
  const std::string d = out_dir("same");
  const std::string in = write_take(d + "/take.csv", 20, 2);
  std::ofstream(d + "/ex.csv") << "frame,p\n0,0\n5,0.5\n10,1\n";
  fs::create_symlink(in, d + "/link.csv");
  const std::string before = slurp(in), ex_before = slurp(d + "/ex.csv");
  const std::vector<std::vector<std::string>> cases = {
      {RIGMAP_EXE, "convert", in, in},
      {RIGMAP_EXE, "convert", in, d + "/./take.csv"},
      {RIGMAP_EXE, "convert", in, d + "/link.csv"},
      {RIGMAP_EXE, "retarget", "--source", in, "--examples", d + "/ex.csv", "-o", in},
      {RIGMAP_EXE, "retarget", "--source", in, "--examples", d + "/ex.csv", "-o", d + "/ex.csv"},
  };
  for (const auto& argv : cases) {
    const ChildResult r = run_child(argv, d + "/log.txt");
    EXPECT_EQ(r.exit_code, 2) << argv.back() << "\n" << r.output;
    EXPECT_NE(r.output.find("input"), std::string::npos) << r.output;
    EXPECT_EQ(slurp(in), before) << argv.back();
    EXPECT_EQ(slurp(d + "/ex.csv"), ex_before) << argv.back();
  }
  // A model file named like an input.
  const ChildResult r = run_child({RIGMAP_EXE, "retarget", "--source", in, "--examples",
                                   d + "/ex.csv", "-o", d + "/p.csv", "--model-out", d + "/ex.csv"},
                                  d + "/log.txt");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(slurp(d + "/ex.csv"), ex_before);
}

namespace {

bool is_temporary(const fs::path& p) {
  const std::string n = p.filename().string();
  return !n.empty() && n[0] == '.' && n.find(".tmp") != std::string::npos;
}

// Every output file of a run, by relative path, with its content; manifests (which hold
// timings) are left out.
std::map<std::string, std::string> outputs(const std::string& dir,
                                           std::vector<std::string>* temps) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    const std::string rel = fs::relative(e.path(), dir).string();
    if (is_temporary(e.path())) {
      if (temps) temps->push_back(rel);
      continue;
    }
    if (e.path().filename().string().rfind("manifest", 0) == 0) continue;
    if (rel == "log.txt") continue;
    out[rel] = slurp(e.path().string());
    if (rel == "review.json") {
      // The review sidecar names its media by absolute path too (for ShotGrid): the folder's
      // own path, which differs from run to run here, stands as one placeholder.
      const std::string folder = fs::absolute(dir).lexically_normal().generic_string();
      std::string& text = out[rel];
      for (size_t at = text.find(folder); at != std::string::npos; at = text.find(folder, at))
        text.replace(at, folder.size(), "<folder>");
    }
  }
  return out;
}

// Whether a file with its final name is complete, judged by its format's own end marker.
std::string incomplete_reason(const std::string& rel, const std::string& data) {
  const std::string ext = fs::path(rel).extension().string();
  if (data.empty()) return "empty";
  if (ext == ".png") {
    if (data.size() < 12 || data.compare(data.size() - 8, 4, "IEND") != 0) return "no IEND chunk";
  } else if (ext == ".json") {
    if (!nlohmann::json::accept(data)) return "not complete JSON";
  } else if (ext == ".csv") {
    if (data.back() != '\n') return "last line cut";
  } else if (ext == ".anim") {
    if (data.find_last_not_of(" \n") == std::string::npos ||
        data[data.find_last_not_of(" \n")] != '}')
      return "no closing brace";
  } else if (ext == ".mp4") {
    // Top-level boxes must tile the file exactly and include the movie header.
    size_t at = 0;
    bool moov = false;
    while (at + 8 <= data.size()) {
      uint64_t size = (uint64_t(uint8_t(data[at])) << 24) |
                      (uint64_t(uint8_t(data[at + 1])) << 16) |
                      (uint64_t(uint8_t(data[at + 2])) << 8) | uint64_t(uint8_t(data[at + 3]));
      if (data.compare(at + 4, 4, "moov") == 0) moov = true;
      if (size < 8) return "bad box";
      at += size;
    }
    if (at != data.size() || !moov) return "boxes do not tile the file or no moov";
  }
  return "";
}

std::string write_small_job(const std::string& dir) {
  nlohmann::json job = {{"version", 1},
                        {"source", {{"sequence", "builtin:performance"}, {"rig", "builtin:actor"}}},
                        {"character", "builtin:character"},
                        {"examples", {{"suggest", 6}, {"artist", "builtin:artist"}}},
                        {"methods", {"rls-none-linear", "rls-lle-rbf"}},
                        {"outputs",
                         {{"video", "clip.mp4"},
                          {"frames", "frames"},
                          {"sheet", "sheet.png"},
                          {"tracks", "tracks"},
                          {"models", "models"}}},
                        {"render", {{"size", {32, 32}}, {"sheet_frames", 4}, {"frames", "0-29"}}}};
  const std::string path = dir + "/job.json";
  std::ofstream(path) << job.dump(2);
  return path;
}

}  // namespace

// A run killed at several moments leaves only complete files under their final names, and the
// rerun gives exactly the files of an uninterrupted run.
TEST(Interrupted, KilledRunLeavesCompleteFilesAndRerunMatches) {
  const std::string base = out_dir("killed");
  const std::string job = write_small_job(base);
  const std::string ref = base + "/ref";
  const ChildResult full = run_child({RIGMAP_EXE, "-q", "run", job, "-o", ref}, base + "/ref.log");
  ASSERT_EQ(full.exit_code, 0) << full.output;
  const auto expected = outputs(ref, nullptr);
  ASSERT_GT(expected.size(), 30u) << "frames, tracks, models, sheet and clip";
  ASSERT_TRUE(expected.count("clip.mp4"));

  int killed = 0;
  for (const double fraction : {0.15, 0.45, 0.75, 0.95}) {
    SCOPED_TRACE("killed at " + std::to_string(fraction) + " of a full run");
    const std::string dir = base + "/k" + std::to_string(int(fraction * 100));
    const ChildResult k = run_child({RIGMAP_EXE, "-q", "run", job, "-o", dir}, base + "/k.log",
                                    fraction * full.seconds);
    if (k.signal != SIGKILL) {
      // Run times vary from run to run: a late moment may come after the run ended. Then it must
      // simply have succeeded (its files are compared with the reference below).
      EXPECT_EQ(k.exit_code, 0) << "the run ended before the kill, and failed: " << k.output;
    } else {
      ++killed;
    }
    std::vector<std::string> temps;
    if (fs::exists(dir)) {
      for (const auto& [rel, data] : outputs(dir, &temps)) {
        const std::string why = incomplete_reason(rel, data);
        EXPECT_EQ(why, "") << rel << " is under its final name but incomplete";
        if (why.empty() && expected.count(rel)) {
          EXPECT_TRUE(expected.at(rel) == data)
              << rel << " is complete but differs from the uninterrupted run's";
        }
      }
    }
    const ChildResult again = run_child({RIGMAP_EXE, "-q", "run", job, "-o", dir}, base + "/r.log");
    ASSERT_EQ(again.exit_code, 0) << again.output;
    const auto got = outputs(dir, nullptr);
    EXPECT_EQ(got.size(), expected.size());
    for (const auto& [rel, data] : expected) {
      auto it = got.find(rel);
      if (it == got.end()) {
        ADD_FAILURE() << rel << " missing after the rerun";
      } else {
        EXPECT_TRUE(it->second == data) << rel << " differs from the uninterrupted run's";
      }
    }
  }
  EXPECT_GE(killed, 2) << "too few of the four moments came before the run ended";
}

// An image size over 16384 pixels a side is refused with a message before anything is allocated:
// on the command line and in a job file.
TEST(HostileSizes, ImageOver16384PixelsIsRefused) {
  const std::string d = out_dir("image_size");
  const ChildResult demo =
      run_child({RIGMAP_EXE, "demo", "-o", d + "/demo", "--size", "20000"}, d + "/log.txt");
  EXPECT_TRUE(demo.exit_code == 1 || demo.exit_code == 2) << demo.exit_code << "\n" << demo.output;
  EXPECT_NE(demo.output.find("16384"), std::string::npos) << demo.output;
  EXPECT_FALSE(fs::exists(d + "/demo/frames")) << "nothing rendered";
  write_small_job(d);
  nlohmann::json job = nlohmann::json::parse(slurp(d + "/job.json"));
  job["render"]["size"] = {64, 20000};
  std::ofstream(d + "/big.json") << job.dump();
  const ChildResult run =
      run_child({RIGMAP_EXE, "run", d + "/big.json", "-o", d + "/out"}, d + "/log.txt");
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("16384"), std::string::npos) << run.output;
  EXPECT_FALSE(fs::exists(d + "/out/frames"));
}

// Options the libraries refuse (an x264 preset libx264 does not know) are bad input, exit 2
// naming the output and the option, not a failed stage (exit 3); no video is left behind.
TEST(BadOptions, UnknownVideoPresetIsExit2) {
  const std::string d = out_dir("preset");
  const std::string params = d + "/params.csv";
  std::ofstream(params) << "frame,jawOpen\n0,0.2\n1,0.6\n";
  const ChildResult render =
      run_child({RIGMAP_EXE, "render", "--rig", "builtin:actor", "--params", params, "--size",
                 "32x32", "-o", d + "/frames", "--video", d + "/clip.mp4", "--preset", "bogus"},
                d + "/log.txt");
  EXPECT_EQ(render.exit_code, 2) << render.output;
  EXPECT_NE(render.output.find(d + "/clip.mp4: preset: unknown x264 preset 'bogus'"),
            std::string::npos)
      << render.output;
  EXPECT_FALSE(fs::exists(d + "/clip.mp4"));
  write_small_job(d);
  nlohmann::json job = nlohmann::json::parse(slurp(d + "/job.json"));
  job["render"]["preset"] = "bogus";
  std::ofstream(d + "/bad_preset.json") << job.dump();
  const ChildResult run =
      run_child({RIGMAP_EXE, "run", d + "/bad_preset.json", "-o", d + "/out"}, d + "/log.txt");
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("render.preset: unknown x264 preset 'bogus'"), std::string::npos)
      << run.output;
  EXPECT_FALSE(fs::exists(d + "/out/clip.mp4"));
  EXPECT_FALSE(fs::exists(d + "/out/models")) << "refused before any work (the fit stage)";

  // render.codec: ProRes only into a .mov (outputs.video), and only the codecs rigmap writes.
  job["render"]["preset"] = "veryfast";
  for (const auto& [codec, message] :
       {std::pair<std::string, std::string>{"prores",
                                            "render.codec: ProRes is written into "
                                            "QuickTime only: expected a .mov path"},
        {"dnxhd", "render.codec: unknown video codec 'dnxhd', expected h264 or prores"}}) {
    job["render"]["codec"] = codec;
    std::ofstream(d + "/bad_codec.json") << job.dump();
    const ChildResult bad =
        run_child({RIGMAP_EXE, "run", d + "/bad_codec.json", "-o", d + "/out"}, d + "/log.txt");
    EXPECT_EQ(bad.exit_code, 2) << bad.output;
    EXPECT_NE(bad.output.find(message), std::string::npos) << bad.output;
    EXPECT_FALSE(fs::exists(d + "/out/models")) << "refused before any work (the fit stage)";
  }
}

// Job and model files the fuzzers found (tests/data/regress/): refused as bad input naming the
// file, by the readers and by the command line (exit 2).
TEST(FuzzRegressions, JobAndModelFilesAreRefusedCleanly) {
  const std::string dir = std::string(RIGMAP_TEST_DATA) + "/regress";
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string p = e.path().string(), name = e.path().filename().string();
    auto ends = [&](const std::string& s) {
      return name.size() > s.size() && name.compare(name.size() - s.size(), s.size(), s) == 0;
    };
    if (!ends(".job.json") && !ends(".model.json")) continue;
    ++n;
    const std::string d = out_dir("regress_" + name);
    const ChildResult r = ends(".job.json")
                              ? run_child({RIGMAP_EXE, "run", p, "-o", d + "/out"}, d + "/log.txt")
                              : run_child({RIGMAP_EXE, "apply", "--model", p, "--source",
                                           write_take(d + "/take.csv", 10, 2), "-o", d + "/o.csv"},
                                          d + "/log.txt");
    EXPECT_EQ(r.exit_code, 2) << name << "\n" << r.output;
    EXPECT_NE(r.output.find(name), std::string::npos) << "names the file:\n" << r.output;
    EXPECT_NE(r.output.find("JSON"), std::string::npos) << r.output;
  }
  EXPECT_GE(n, 2);
}

// A render streams its frames: 10,000 frames (PNG files and an H.264 video) use the same memory
// as 1,000, within 16 MB, where holding the 64 x 64 RGBA frames would take 150 MB more. The rig
// is the small OBJ set in tests/data so that 11,000 frames take seconds.
TEST(Limits, TenThousandFrameRenderUsesConstantMemory) {
  const std::string d = out_dir("stream");
  const std::string params = d + "/params.csv";
  {
    std::ofstream f(params);
    f << "frame,up,wide\n";
    for (int i = 0; i < 10000; ++i) {
      f << i << "," << 0.5 + 0.5 * std::sin(0.05 * i) << "," << 0.5 + 0.5 * std::sin(0.031 * i)
        << "\n";
    }
  }
  const std::string rig = std::string(RIGMAP_TEST_DATA) + "/rig/objset";
  auto render = [&](const std::string& frames, const std::string& name) {
    fs::remove_all(d + "/" + name);
    const ChildResult r =
        run_child({RIGMAP_EXE, "render", "--rig", rig, "--params", params, "--frames", frames,
                   "--size", "64x64", "-o", d + "/" + name, "--video", d + "/" + name + ".mp4"},
                  d + "/" + name + ".log");
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return r;
  };
  const ChildResult small = render("0-999", "k1");
  const ChildResult big = render("0-9999", "k10");
  long pngs = 0;
  for (const auto& e : fs::directory_iterator(d + "/k10")) pngs += e.path().extension() == ".png";
  EXPECT_EQ(pngs, 10000);
  EXPECT_GT(fs::file_size(d + "/k10.mp4"), fs::file_size(d + "/k1.mp4"));
  std::printf("peak resident memory: 1,000 frames %.1f MB, 10,000 frames %.1f MB\n",
              small.peak_rss_kb / 1024.0, big.peak_rss_kb / 1024.0);
  ASSERT_GT(small.peak_rss_kb, 0);
  if (cli_test::kAddressSanitizer) {
    std::printf(
        "(AddressSanitizer build: its quarantine grows with what is freed; not compared)\n");
  } else {
    EXPECT_LT(big.peak_rss_kb - small.peak_rss_kb, 16 * 1024);
  }
  fs::remove_all(d);  // 40 MB of frames
}
