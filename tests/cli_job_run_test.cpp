// End-to-end runs of `rigmap run` / `rigmap encode` through the executable: shards agree with a
// whole run, encode joins shards into the same video, reruns resume, missing frames are listed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_golden_util.h"
#include "cli_test_util.h"
#include "render/compositor.h"
#include "render/image_io.h"

namespace fs = std::filesystem;

namespace {

using cli_test::rigmap;
using cli_test::slurp;

}  // namespace

class JobRun : public ::testing::Test {
 protected:
  void SetUp() override {
    // ctest runs tests in parallel processes: each test gets its own folder.
    dir_ = fs::path(RIGMAP_TEST_OUTPUT) / "job_run" /
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    // A small clip: 24 frames of the built-in take, 64x64 panels, two methods.
    nlohmann::json job = {
        {"source", {{"sequence", "builtin:performance"}, {"rig", "builtin:actor"}}},
        {"character", "builtin:character"},
        {"examples", {{"suggest", 6}, {"artist", "builtin:artist"}}},
        {"methods", {"rls-lle-linear", {{"name", "svr-none-rbf"}, {"caption", "SVR"}}}},
        {"render", {{"size", {64, 64}}, {"frames", "0-23"}, {"plot", {"smile"}}}}};
    job_ = (dir_ / "job.json").string();
    std::ofstream(job_) << job.dump(2);
  }
  fs::path dir_;
  std::string job_;
};

TEST_F(JobRun, ShardsEqualAWholeRunAndEncodeJoinsThem) {
  const fs::path sharded = dir_ / "sharded", whole = dir_ / "whole";
  cli_test::RunResult r = rigmap("run " + job_ + " -o " + sharded.string() + " --stage fit");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(fs::exists(sharded / "models" / "svr-none-rbf.json"));
  EXPECT_TRUE(fs::exists(sharded / "tracks" / "rls-lle-linear.anim"));
  for (int i = 0; i < 4; ++i) {
    r = rigmap("run " + job_ + " -o " + sharded.string() + " --stage render --shard " +
               std::to_string(i) + "/4");
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_TRUE(fs::exists(sharded / ("manifest-render-shard" + std::to_string(i) + ".json")));
  }
  EXPECT_FALSE(fs::exists(sharded / "comparison.mp4")) << "a shard writes no video";
  r = rigmap("run " + job_ + " -o " + whole.string() + " -q");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(r.output.empty()) << "--quiet prints nothing: " << r.output;
  ASSERT_TRUE(fs::exists(whole / "comparison.mp4"));
  ASSERT_TRUE(fs::exists(whole / "sheet.png"));
  ASSERT_TRUE(fs::exists(whole / "manifest.json"));

  int frames = 0;
  for (const auto& e : fs::directory_iterator(whole / "frames")) {
    const fs::path other = sharded / "frames" / e.path().filename();
    ASSERT_TRUE(fs::exists(other)) << other;
    EXPECT_EQ(slurp(e.path()), slurp(other)) << e.path().filename() << " differs";
    ++frames;
  }
  EXPECT_EQ(frames, 24);
  EXPECT_TRUE(fs::exists(whole / "frames" / "frame_00023.png"));

  r = rigmap("encode " + sharded.string() + " -o " + (sharded / "joined.mp4").string());
  ASSERT_EQ(r.status, 0) << r.output;
  r = rigmap("encode " + whole.string() + " -o " + (whole / "joined.mp4").string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(slurp(sharded / "joined.mp4"), slurp(whole / "joined.mp4"));
  EXPECT_EQ(slurp(whole / "comparison.mp4"), slurp(whole / "joined.mp4"))
      << "encoding the frames gives the video the whole run wrote";

  // The manifest names its inputs and outputs with checksums.
  const auto manifest = nlohmann::json::parse(slurp(whole / "manifest.json"));
  EXPECT_EQ(manifest["renderer"].get<std::string>().empty(), false);
  bool has_video = false;
  for (const auto& o : manifest["outputs"]) {
    has_video = has_video || o["path"] == "comparison.mp4";
    EXPECT_EQ(o["sha256"].get<std::string>().size(), 64u);
  }
  EXPECT_TRUE(has_video);
}

TEST_F(JobRun, RerunKeepsCompleteFramesAndEncodeListsMissingOnes) {
  const fs::path out = dir_ / "resume";
  cli_test::RunResult r = rigmap("run " + job_ + " -o " + out.string());
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string before = slurp(out / "frames" / "frame_00005.png");
  fs::remove(out / "frames" / "frame_00007.png");
  fs::remove(out / "frames" / "frame_00008.png");
  fs::remove(out / "frames" / "frame_00020.png");
  r = rigmap("encode " + out.string() + " -o " + (out / "x.mp4").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("3 of 24 frames are missing: 7-8, 20"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out / "x.mp4"));

  r = rigmap("run " + job_ + " -o " + out.string() + " --stage render");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("21 frames were already complete"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(out / "frames" / "frame_00007.png"));
  EXPECT_EQ(slurp(out / "frames" / "frame_00005.png"), before);
  r = rigmap("encode " + out.string() + " -o " + (out / "x.mp4").string());
  EXPECT_EQ(r.status, 0) << r.output;
}

TEST_F(JobRun, ABadJobFailsBeforeAnyWork) {
  const std::string bad = (dir_ / "bad.json").string();
  std::ofstream(bad) << R"({"source": "nope.csv", "character": "builtin:character",
                            "examples": "nope-examples.csv", "methods": ["svr-lle-rbf"]})";
  const cli_test::RunResult r = rigmap("run " + bad + " -o " + (dir_ / "bad-out").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("2 problems"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "bad-out")) << "nothing is written for a bad job";
  EXPECT_EQ(rigmap("encode " + (dir_ / "nowhere").string() + " -o x.mp4").status, 2);
}

TEST_F(JobRun, AMethodSmoothsItsTrackWhenItsOptionsSaySo) {
  nlohmann::json job = {
      {"source", "builtin:performance"},
      {"character", "builtin:character"},
      {"examples", {{"suggest", 8}, {"artist", "builtin:artist"}}},
      {"methods",
       {{{"name", "rls-none-linear"}, {"caption", "plain"}},
        {{"name", "rls-none-linear"}, {"caption", "smoothed"}, {"options", {{"smooth", 0.2}}}}}}};
  const std::string path = (dir_ / "smooth.json").string();
  std::ofstream(path) << job.dump(2);
  const fs::path out = dir_ / "out";
  const cli_test::RunResult r = rigmap("run " + path + " -o " + out.string() + " --stage fit");
  ASSERT_EQ(r.status, 0) << r.output;
  // The two models, told apart by their captions.
  std::map<std::string, fs::path> models;
  for (const auto& e : fs::directory_iterator(out / "models")) {
    models[nlohmann::json::parse(slurp(e.path())).value("caption", "")] = e.path();
  }
  ASSERT_EQ(models.size(), 2u);
  ASSERT_EQ(models.count("plain"), 1u);
  ASSERT_EQ(models.count("smoothed"), 1u);
  EXPECT_FALSE(nlohmann::json::parse(slurp(models["plain"])).contains("smooth_seconds"));
  EXPECT_EQ(nlohmann::json::parse(slurp(models["smoothed"])).value("smooth_seconds", 0.0), 0.2);
  const fs::path tracks = out / "tracks";
  EXPECT_NE(slurp(tracks / (models["plain"].stem().string() + ".csv")),
            slurp(tracks / (models["smoothed"].stem().string() + ".csv")));

  job["methods"][1]["options"]["smooth"] = -1;
  std::ofstream(path) << job.dump(2);
  const cli_test::RunResult bad = rigmap("run " + path + " -o " + (dir_ / "bad").string());
  EXPECT_EQ(bad.status, 2) << bad.output;
  EXPECT_NE(bad.output.find("smooth"), std::string::npos) << bad.output;
}

namespace {

// Whether `panel` appears, pixel for pixel (RGB), somewhere inside `frame`.
bool contains_panel(const render::Image& frame, const render::Image& panel) {
  for (int y = 0; y + panel.height <= frame.height; ++y) {
    for (int x = 0; x + panel.width <= frame.width; ++x) {
      bool same = true;
      for (int py = 0; same && py < panel.height; ++py) {
        for (int px = 0; same && px < panel.width; ++px) {
          same =
              std::equal(panel.pixel(px, py), panel.pixel(px, py) + 3, frame.pixel(x + px, y + py));
        }
      }
      if (same) return true;
    }
  }
  return false;
}

}  // namespace

TEST_F(JobRun, ASmoothedMethodsPanelsShowTheTrackItsFitStageWrote) {
  // The same method twice, once smoothed: the smoothed panel is what `rigmap render` draws of
  // tracks/rls-none-linear-2.csv (the smoothed track), not the unsmoothed model's output.
  nlohmann::json job = {
      {"source", "builtin:performance"},
      {"character", "builtin:character"},
      {"examples", {{"suggest", 8}, {"artist", "builtin:artist"}}},
      {"methods",
       {{{"name", "rls-none-linear"}, {"caption", "plain"}},
        {{"name", "rls-none-linear"}, {"caption", "smoothed"}, {"options", {{"smooth", 0.5}}}}}},
      {"outputs", {{"video", ""}, {"sheet", ""}}},
      {"render", {{"size", {64, 64}}, {"frames", "30-89"}}}};
  const std::string path = (dir_ / "smooth.json").string();
  std::ofstream(path) << job.dump(2);
  const fs::path out = dir_ / "out";
  cli_test::RunResult r = rigmap("run " + path + " -o " + out.string());
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string render_args = " --rig builtin:character --frames 30-89 --size 64x64 -o ";
  r = rigmap("render --params " + (out / "tracks" / "rls-none-linear.csv").string() + render_args +
             (dir_ / "plain").string());
  ASSERT_EQ(r.status, 0) << r.output;
  r = rigmap("render --params " + (out / "tracks" / "rls-none-linear-2.csv").string() +
             render_args + (dir_ / "smoothed").string());
  ASSERT_EQ(r.status, 0) << r.output;
  // Frames where the mapping does not guess (no outline over the panels), the two tracks apart.
  const nlohmann::json clip = nlohmann::json::parse(slurp(out / "clip.json"));
  const auto flags = clip["extrapolation"].get<std::vector<double>>();
  int checked = 0;
  for (int frame = 30; frame < 90 && checked < 6; frame += 3) {
    if (flags.at(static_cast<size_t>(frame)) > 1.0) continue;
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05d.png", frame);
    const render::Image plain = render::read_image((dir_ / "plain" / name).string());
    const render::Image smoothed = render::read_image((dir_ / "smoothed" / name).string());
    if (plain.pixels == smoothed.pixels) continue;
    const render::Image composed = render::read_image((out / "frames" / name).string());
    EXPECT_TRUE(contains_panel(composed, smoothed)) << name << ": the smoothed track is not shown";
    EXPECT_TRUE(contains_panel(composed, plain)) << name;
    ++checked;
  }
  EXPECT_GT(checked, 0) << "no frame where smoothing changes the panel";
}

TEST_F(JobRun, ATruthAddsErrorViewsOnOneScaleForEveryShard) {
  // A truth for the character: the mouth opens and the smile fades over the first frames.
  const fs::path truth = dir_ / "truth.csv";
  {
    std::ofstream out(truth);
    out << "frame,mouth_open,smile\n";
    for (int i = 0; i < 30; ++i) out << i << "," << i / 29.0 << "," << 1.0 - i / 29.0 << "\n";
  }
  nlohmann::json job = nlohmann::json::parse(slurp(job_));
  job["render"]["frames"] = "0-3";
  job["render"]["truth"] = truth.string();
  const std::string truth_job = (dir_ / "truth.json").string();
  std::ofstream(truth_job) << job.dump(2);

  const fs::path whole = dir_ / "whole", sharded = dir_ / "sharded";
  cli_test::RunResult r = rigmap("run " + truth_job + " -o " + whole.string() + " -q");
  ASSERT_EQ(r.status, 0) << r.output;
  ASSERT_EQ(rigmap("run " + truth_job + " -o " + sharded.string() + " --stage fit -q").status, 0);
  for (int i = 0; i < 2; ++i) {
    r = rigmap("run " + truth_job + " -o " + sharded.string() + " --stage render -q --shard " +
               std::to_string(i) + "/2");
    ASSERT_EQ(r.status, 0) << r.output;
  }
  // Source, truth and the two methods over blank cells and the two error views.
  render::CompositorOptions layout;
  layout.panel_width = layout.panel_height = 64;
  layout.captions = std::vector<std::string>(8, "x");
  layout.columns = 4;
  const render::Compositor compositor(layout);
  const render::Image first = render::read_image((whole / "frames" / "frame_00000.png").string());
  EXPECT_EQ(first.width, compositor.width());
  EXPECT_GT(first.height, compositor.height()) << "and the curve strip";
  // The same pixels from the shards: the scale comes from the whole clip, not a shard's frames.
  for (int frame = 0; frame <= 3; ++frame) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05d.png", frame);
    EXPECT_EQ(slurp(whole / "frames" / name), slurp(sharded / "frames" / name)) << name;
  }
  // A missing truth file is a problem of the job, found before any work.
  job["render"]["truth"] = (dir_ / "no-truth.csv").string();
  std::ofstream(truth_job) << job.dump(2);
  r = rigmap("run " + truth_job + " -o " + (dir_ / "bad").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("render.truth"), std::string::npos) << r.output;
}

TEST_F(JobRun, ExtrapolatingFramesAreMarkedAndCanBeRenderedAlone) {
  nlohmann::json job = nlohmann::json::parse(slurp(job_));
  job["render"]["frames"] = "extrapolating";
  const std::string guessing_job = (dir_ / "guessing.json").string();
  std::ofstream(guessing_job) << job.dump(2);
  const fs::path out = dir_ / "guessing";
  cli_test::RunResult r = rigmap("run " + guessing_job + " -o " + out.string() + " -q");
  ASSERT_EQ(r.status, 0) << r.output;
  // clip.json holds every source frame's flag and the labelled frames; the frames rendered are
  // exactly those whose flag is over 1.
  const auto clip = nlohmann::json::parse(slurp(out / "clip.json"));
  const auto flag = clip["extrapolation"].get<std::vector<double>>();
  EXPECT_EQ(clip["labelled"].size(), 6u);
  std::vector<int> expected, rendered;
  for (size_t f = 0; f < flag.size(); ++f) {
    if (flag[f] > 1.0) expected.push_back(static_cast<int>(f));  // builtin take: frame = row
  }
  ASSERT_FALSE(expected.empty()) << "the built-in take extrapolates somewhere";
  ASSERT_LT(expected.size(), flag.size());
  for (const auto& e : fs::directory_iterator(out / "frames")) {
    rendered.push_back(std::stoi(e.path().filename().string().substr(6, 5)));
  }
  std::sort(rendered.begin(), rendered.end());
  EXPECT_EQ(rendered, expected);
  // Each of them marks the methods' panels (an orange outline), not the source's.
  render::CompositorOptions layout;
  layout.panel_width = layout.panel_height = 64;
  layout.captions = {"source", "a", "b"};
  const render::Compositor compositor(layout);
  char name[32];
  std::snprintf(name, sizeof name, "frame_%05d.png", expected.front());
  const render::Image image = render::read_image((out / "frames" / name).string());
  const uint8_t* method = image.pixel(compositor.panel_x(1), compositor.panel_y(1) + 32);
  const uint8_t* source = image.pixel(compositor.panel_x(0), compositor.panel_y(0) + 32);
  EXPECT_TRUE(method[0] == 255 && method[2] < 60) << int(method[0]) << " " << int(method[2]);
  EXPECT_FALSE(source[0] == 255 && source[2] < 60);
}

// One frame of a job's clip with a truth and burn-ins keeps its pixels:
// golden/job_truth_review.png.
TEST_F(JobRun, ATruthJobWithBurninsKeepsItsFrame) {
  const fs::path truth = dir_ / "truth.csv";
  {
    std::ofstream out(truth);
    out << "frame,mouth_open,smile\n";
    for (int i = 0; i < 30; ++i) out << i << "," << i / 29.0 << "," << 1.0 - i / 29.0 << "\n";
  }
  nlohmann::json job = nlohmann::json::parse(slurp(job_));
  job["render"]["frames"] = "0-3";
  job["render"]["truth"] = truth.string();
  job["render"]["burnins"] = {{"shot", "sh020"}, {"version", "v3"}, {"date", "2026-01-02"}};
  job["outputs"] = {{"video", ""}, {"sheet", ""}};
  const std::string truth_job = (dir_ / "truth.json").string();
  std::ofstream(truth_job) << job.dump(2);
  const cli_test::RunResult r =
      rigmap("run " + truth_job + " -o " + (dir_ / "out").string() + " -q");
  ASSERT_EQ(r.status, 0) << r.output;
  cli_test::expect_frame_golden(
      (dir_ / "out" / "frames" / "frame_00002.png").string(), "job_truth_review",
      "tests/cli_job_run_test.cpp: rigmap run, the JobRun job (builtin:performance on "
      "builtin:actor, rls-lle-linear and svr-none-rbf on builtin:character), render.truth, "
      "render.burnins (sh020 v3 2026-01-02), 64x64, frame 2");
}
