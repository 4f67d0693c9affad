// render/clip.h: the clip renderer composes exactly what the renderer and the compositor make
// panel by panel, keeps the frames an earlier run completed, sends each sink its frames, and
// spreads contact-sheet frames evenly.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "base/error.h"
#include "render/clip.h"
#include "render/image_io.h"
#include "render/renderer.h"
#include "rig/bind.h"
#include "rig/evaluator.h"
#include "rig/rig.h"

namespace fs = std::filesystem;

namespace {

// A 6-frame track of the built-in character: the mouth opens while the smile changes sign.
retarget::Sequence character_track() {
  retarget::Sequence track;
  track.channels = {"mouth_open", "smile"};
  track.fps = 24.0;
  track.values.resize(6, 2);
  for (int r = 0; r < 6; ++r) {
    track.frames.push_back(100 + r);
    track.values(r, 0) = r / 5.0;
    track.values(r, 1) = 1.0 - 0.4 * r;
  }
  return track;
}

// Records what reaches it.
class RecordingSink : public render::FrameSink {
 public:
  void write(const render::Image& image, int64_t frame) override {
    frames.push_back(frame);
    images.push_back(image);
  }
  void finish() override { finished = true; }
  std::vector<int64_t> frames;
  std::vector<render::Image> images;
  bool finished = false;
};

std::string output_dir(const std::string& name) {
  const fs::path dir = fs::path(RIGMAP_TEST_OUTPUT) / "render" / "clip" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

TEST(RenderClip, ComposesWhatTheRendererAndCompositorMakePanelByPanel) {
  const rig::Rig character = rig::load_rig("builtin:character");
  const retarget::Sequence track = character_track();
  const rig::BoundTrack bound = rig::bind_track(track, character, "track");
  render::GlContext gl;
  render::ClipOptions options;
  options.panel_width = 64;
  options.panel_height = 48;
  render::add_track_curves(track, {"smile"}, {}, "", "plot", "track", options.curves);
  std::vector<render::ClipPanel> panels(2);
  panels[0].caption = "neutral";
  panels[0].rig = &character;
  panels[0].parameters = Eigen::MatrixXd::Zero(6, bound.parameters.cols());
  panels[1].caption = "driven";
  panels[1].rig = &character;
  panels[1].parameters = bound.parameters;
  render::ClipRenderer clip(gl, panels, render::timeline_of(track), options);

  render::Renderer renderer(gl, {64, 48, 4});
  rig::Evaluator evaluator(character);
  const render::Camera camera = render::frame_camera(character.neutral(), 64.0f / 48.0f, {});
  render::CompositorOptions layout;
  layout.panel_width = 64;
  layout.panel_height = 48;
  layout.captions = {"neutral", "driven"};
  const render::Compositor compositor(layout, &options.curves);
  ASSERT_EQ(clip.width(), compositor.width());
  ASSERT_EQ(clip.height(), compositor.height());
  for (int row : {0, 3, 5}) {
    const render::Image neutral =
        renderer.render(evaluator.evaluate(panels[0].parameters.row(row).transpose()), camera, {});
    const render::Image driven =
        renderer.render(evaluator.evaluate(bound.parameters.row(row).transpose()), camera, {});
    render::Image expected;
    compositor.compose({&neutral, &driven}, {track.frames[row], track.frames[row] / 24.0, 24.0},
                       row, expected);
    const render::Image& frame = clip.render_frame(row, 0);
    ASSERT_EQ(frame.pixels, expected.pixels) << "row " << row;
    // The driven panel smiles or opens its mouth: it differs from the neutral one.
    EXPECT_NE(neutral.pixels, driven.pixels) << "row " << row;
  }
}

TEST(RenderClip, KeepsCompleteFramesAndSendsEachSinkItsFrames) {
  const rig::Rig character = rig::load_rig("builtin:character");
  const retarget::Sequence track = character_track();
  render::GlContext gl;
  render::ClipOptions options;
  options.panel_width = options.panel_height = 32;
  options.compose = false;
  std::vector<render::ClipPanel> panels(1);
  panels[0].rig = &character;
  panels[0].parameters = rig::bind_track(track, character, "track").parameters;
  render::ClipRenderer clip(gl, panels, render::timeline_of(track), options);
  EXPECT_EQ(clip.width(), 32);
  EXPECT_EQ(clip.height(), 32);

  const std::string dir = output_dir("keep");
  render::write_image(render::Image(32, 32, {1.0f, 0.0f, 0.0f}), dir + "/frame_00102.png");
  RecordingSink every_frame, new_frames;
  render::ContactSheetSink sheet(dir + "/sheet.png", {102, 105}, {});
  render::ClipRun run;
  run.rows = {1, 2, 3, 5};
  run.sinks = {&every_frame};
  run.new_frames = &new_frames;
  run.sheet = &sheet;
  run.keep_directory = dir;
  run.keep_pattern = "frame_%05d.png";
  std::vector<int64_t> progress;
  run.progress = [&](int64_t done, int64_t total) {
    EXPECT_EQ(total, 4);
    progress.push_back(done);
  };
  const render::ClipStats stats = clip.run(run);
  EXPECT_EQ(stats.rendered, 3);
  EXPECT_EQ(stats.kept, 1);
  EXPECT_EQ(progress, (std::vector<int64_t>{1, 2, 3, 4}));
  EXPECT_EQ(every_frame.frames, (std::vector<int64_t>{101, 102, 103, 105}));
  EXPECT_EQ(new_frames.frames, (std::vector<int64_t>{101, 103, 105}));
  EXPECT_TRUE(every_frame.finished);
  EXPECT_TRUE(new_frames.finished);
  // The kept frame is the file's (red), not a new render.
  EXPECT_EQ(every_frame.images[1].pixel(5, 5)[0], 255);
  EXPECT_EQ(every_frame.images[1].pixel(5, 5)[1], 0);
  EXPECT_EQ(every_frame.images[2].pixels, new_frames.images[1].pixels);
  EXPECT_EQ(sheet.tiles(), 2u);
  EXPECT_TRUE(fs::exists(dir + "/sheet.png"));
}

TEST(RenderClip, SpreadRowsTakesTheEndsAndEvenSteps) {
  EXPECT_EQ(render::spread_rows({0, 1, 2, 3, 4, 5, 6, 7, 8}, 3), (std::vector<int>{0, 4, 8}));
  EXPECT_EQ(render::spread_rows({10, 20, 30}, 8), (std::vector<int>{10, 20, 30}));
  EXPECT_EQ(render::spread_rows({10, 20, 30}, 1), (std::vector<int>{10}));
  EXPECT_TRUE(render::spread_rows({10, 20, 30}, 0).empty());
}

TEST(RenderClip, BadPanelsAndCurvesAreRefused) {
  const rig::Rig character = rig::load_rig("builtin:character");
  const retarget::Sequence track = character_track();
  render::GlContext gl;
  render::ClipOptions options;
  options.panel_width = options.panel_height = 16;
  std::vector<render::ClipPanel> panels(1);
  panels[0].rig = &character;
  panels[0].parameters = Eigen::MatrixXd::Zero(6, 3);  // not the rig's parameter count
  EXPECT_THROW(render::ClipRenderer(gl, panels, render::timeline_of(track), options),
               std::invalid_argument);
  options.compose = false;
  EXPECT_THROW(render::ClipRenderer(gl, {}, render::timeline_of(track), options),
               std::invalid_argument);
  render::CurveSet curves;
  EXPECT_THROW(render::add_track_curves(track, {"pucker"}, {}, "", "--plot", "track", curves),
               rigmap::InputError);
  EXPECT_EQ(render::source_kind("take.MOV"), render::SourceKind::video);
  EXPECT_EQ(render::source_kind("shots/frame_%04d.png"), render::SourceKind::images);
  EXPECT_EQ(render::source_kind("take.csv"), render::SourceKind::track);
}

}  // namespace
