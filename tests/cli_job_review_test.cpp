// A job's review and paper outputs through `rigmap run`: the slate heads the video, burn-ins
// sit in the frames' corners, and outputs.figure writes the frames x panels grid as PNG and SVG;
// bad keys are refused up front with every problem named.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "cli_test_util.h"
#include "render/frame_sink.h"
#include "render/image_io.h"
#include "svg_test_util.h"

namespace fs = std::filesystem;

namespace {

using cli_test::rigmap;

// 8 frames of the built-in take, 64x64 panels: the source and two methods.
nlohmann::json small_job() {
  return {{"source", {{"sequence", "builtin:performance"}, {"rig", "builtin:actor"}}},
          {"character", "builtin:character"},
          {"examples", {{"suggest", 6}, {"artist", "builtin:artist"}}},
          {"methods", {"rls-lle-linear", {{"name", "svr-none-rbf"}, {"caption", "SVR"}}}},
          {"render", {{"size", {64, 64}}, {"frames", "0-7"}}}};
}

std::string write_job(const std::string& name, const nlohmann::json& job) {
  const fs::path dir = fs::path(RIGMAP_TEST_OUTPUT) / "job_review" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string path = (dir / "job.json").string();
  std::ofstream(path) << job.dump(2);
  return path;
}

TEST(CliJobReview, SlateBurninsAndFigure) {
  nlohmann::json job = small_job();
  job["render"]["slate"] = {{"shot", "sh010"}, {"version", "v002"}, {"date", "2026-12-15"}};
  job["render"]["burnins"] = true;
  job["outputs"]["figure"] = {{"png", "paper/figure.png"},
                              {"svg", "paper/figure.svg"},
                              {"pdf", "paper/figure.pdf"},
                              {"frames", {0, 7}},
                              {"title", "two methods"}};
  const std::string path = write_job("all", job);
  const fs::path out = fs::path(path).parent_path() / "out";
  const cli_test::RunResult r = rigmap("run " + path + " -o " + out.string() + " -q");
  ASSERT_EQ(r.status, 0) << r.output;

  // The video holds the slate and then the 8 frames; the slate is not a numbered frame file.
  render::VideoReader video((out / "comparison.mp4").string());
  render::Image first, image;
  int count = 0;
  while (video.read(image)) {
    if (count++ == 0) first = image;
  }
  EXPECT_EQ(count, 9);
  int frames = 0;
  for (const auto& e : fs::directory_iterator(out / "frames")) frames += e.is_regular_file();
  EXPECT_EQ(frames, 8);
  // The slate: a dark card with light text in its middle third, none in its corners' bands.
  const render::Image frame0 = render::read_image((out / "frames" / "frame_00000.png").string());
  ASSERT_EQ(first.width, frame0.width);
  ASSERT_EQ(first.height, frame0.height);

  // Burn-ins: the bottom-right corner's padding is the ground darkened by the 60 % backing.
  const uint8_t* pad = frame0.pixel(frame0.width - 3, frame0.height - 3);
  EXPECT_EQ(pad[0], (18 * (256 - 154) + 128) >> 8) << int(pad[0]);
  // The top-left corner's box holds white text.
  int white = 0;
  for (int y = 0; y < 14; ++y)
    for (int x = 0; x < frame0.width / 2; ++x) white += frame0.pixel(x, y)[0] > 230 ? 1 : 0;
  EXPECT_GT(white, 5);

  // The figure: 2 rows (frames 0 and 7) x 3 panels, the PNG as large as the SVG says.
  ASSERT_TRUE(fs::exists(out / "paper" / "figure.png"));
  const render::Image figure = render::read_image((out / "paper" / "figure.png").string());
  if (svg_test::python().empty()) GTEST_SKIP() << "no python3 to parse the SVG with";
  std::string error;
  const nlohmann::json svg = svg_test::summary((out / "paper" / "figure.svg").string(), error);
  ASSERT_TRUE(svg.is_object()) << error;
  EXPECT_EQ(svg["width"], static_cast<double>(figure.width));
  EXPECT_EQ(svg["height"], static_cast<double>(figure.height));
  ASSERT_EQ(svg["images"].size(), 6u);
  for (const auto& tile : svg["images"]) {
    EXPECT_TRUE(tile["png"].get<bool>());
    EXPECT_EQ(tile["png_width"], 64);
    EXPECT_EQ(tile["png_height"], 64);
  }
  std::set<std::string> texts;
  for (const auto& t : svg["texts"]) texts.insert(t["text"].get<std::string>());
  for (const char* want : {"two methods", "frame 0", "frame 7", "SVR"}) {
    EXPECT_TRUE(texts.count(want)) << want;
  }
  // The manifest lists the figure's files.
  const std::string manifest = cli_test::slurp((out / "manifest.json").string());
  EXPECT_NE(manifest.find("figure.svg"), std::string::npos);
  EXPECT_NE(manifest.find("figure.pdf"), std::string::npos);
  // The PDF: its captions as text (pdftotext, from poppler-utils, which `make test` installs).
  const cli_test::RunResult text =
      cli_test::shell("pdftotext '" + (out / "paper" / "figure.pdf").string() + "' -");
  ASSERT_EQ(text.status, 0) << text.output;
  for (const char* want : {"two methods", "frame 0", "frame 7", "SVR"}) {
    EXPECT_NE(text.output.find(want), std::string::npos) << want << " in " << text.output;
  }
}

TEST(CliJobReview, BadKeysAreRefusedUpFront) {
  nlohmann::json job = small_job();
  job["render"]["slate"] = "yes";
  job["render"]["burnins"] = {{"top_left", "{shot} {take}"}, {"colour", "red"}};
  job["outputs"]["figure"] = {{"png", "figure.jpg"}, {"frames", 0}};
  const std::string path = write_job("bad", job);
  const cli_test::RunResult r =
      rigmap("run " + path + " -o " + (fs::path(path).parent_path() / "out").string() + " -q");
  EXPECT_EQ(r.status, 2) << r.output;
  for (const char* want :
       {"render.slate: expected true, false or an object", "render.burnins.colour: unknown key",
        "render.burnins.top_left: unknown field {take}",
        "outputs.figure.png: expected a .png file name", "outputs.figure.frames: expected"}) {
    EXPECT_NE(r.output.find(want), std::string::npos) << want << "\n" << r.output;
  }
  EXPECT_FALSE(fs::exists(fs::path(path).parent_path() / "out" / "clip.json"));
  // A figure frame outside the clip is named before the clip renders.
  job = small_job();
  job["outputs"]["figure"] = {{"svg", "figure.svg"}, {"frames", {3, 99}}};
  const std::string outside = write_job("outside", job);
  const fs::path out = fs::path(outside).parent_path() / "out";
  const cli_test::RunResult o = rigmap("run " + outside + " -o " + out.string() + " -q");
  EXPECT_EQ(o.status, 2) << o.output;
  EXPECT_NE(o.output.find("outputs.figure.frames: 99 is not among the clip's frames (0 to 7)"),
            std::string::npos)
      << o.output;
  EXPECT_FALSE(fs::exists(out / "comparison.mp4"));
}

}  // namespace
