// Golden images of the built-in faces (golden/*.png + *.json) and the golden helper itself.
//
// Exact pixels on the renderer that recorded a golden, Blender's loose tier elsewhere.
// RIGMAP_UPDATE_GOLDEN=1 rewrites only failing or missing goldens; on failure actual, expected
// and diff images go to RIGMAP_TEST_OUTPUT/render/golden.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <ostream>
#include <sstream>

#include "render/camera.h"
#include "render/clip.h"
#include "render/compositor.h"
#include "render/contact_sheet.h"
#include "render/gl_context.h"
#include "render/golden.h"
#include "render/image_io.h"
#include "render/occlusion.h"
#include "render/renderer.h"
#include "render/review.h"
#include "render/timeline.h"
#include "render_test_util.h"
#include "rig/bind.h"
#include "rig/evaluator.h"
#include "rig/mesh_io.h"
#include "rig/rig.h"

namespace fs = std::filesystem;

namespace {

constexpr int kPanel = 256;

// One GL context and renderer for the whole file (the context is tied to this thread).
struct Gl {
  render::GlContext context;
  render::Renderer renderer{context, {kPanel, kPanel, 4}};
};
Gl& gl() {
  static Gl instance;
  return instance;
}

const rig::Rig& builtin(const std::string& name) {
  static std::map<std::string, std::unique_ptr<rig::Rig>> rigs;
  auto& slot = rigs[name];
  if (!slot) slot = std::make_unique<rig::Rig>(rig::load_rig("builtin:" + name));
  return *slot;
}

using Params = std::vector<std::pair<std::string, double>>;

std::string describe(const std::string& rig_name, const Params& params, render::ViewPreset view) {
  std::ostringstream s;
  s << "tests/render_golden_test.cpp: builtin:" << rig_name << ", view "
    << render::view_preset_name(view) << ", " << kPanel << "x" << kPanel << " 4x MSAA";
  for (const auto& [k, v] : params) s << ", " << k << "=" << v;
  return s.str();
}

// The flat look (render::Look{}), or the studio look (the commands' default) with the neutral's
// occlusion baked here.
render::Image render_face(const std::string& rig_name, const Params& params,
                          render::ViewPreset view, bool wireframe = false, bool studio = false) {
  const rig::Rig& rig = builtin(rig_name);
  rig::Evaluator evaluator(rig);
  Eigen::VectorXd p = rig.default_parameters();
  for (const auto& [name, value] : params) {
    const int i = rig.parameter_index(name);
    EXPECT_GE(i, 0) << rig_name << " has no parameter " << name;
    if (i >= 0) p[i] = value;
  }
  render::CameraOptions camera_options;
  camera_options.view = view;
  // Framed on the neutral (as for a clip), then posed.
  const render::Camera camera = render::frame_camera(rig.neutral(), 1.0f, camera_options);
  render::Look look = studio ? render::studio_look() : render::Look{};
  look.wireframe = wireframe;
  gl().renderer.set_topology(rig.neutral());
  gl().renderer.set_occlusion(studio ? render::bake_occlusion(rig.neutral())
                                     : std::vector<float>{});
  return gl().renderer.render(evaluator.evaluate(p), camera, look);
}

void expect_golden(const render::Image& image, const std::string& name,
                   const std::string& made_by) {
  render::GoldenOptions options;
  options.golden_dir = RIGMAP_GOLDEN_DIR;
  options.output_dir = render_test::output_dir("golden");
  options.renderer = gl().context.renderer_string();
  options.made_by = made_by;
  options.update = render::golden_update_requested();
  const render::GoldenResult result = render::check_golden(image, name, options);
  EXPECT_TRUE(result.passed) << result.message;
  if (result.updated) std::printf("[ golden   ] %s\n", result.message.c_str());
}

struct FaceCase {
  std::string golden;
  std::string rig;
  Params params;
  render::ViewPreset view;
  bool wireframe = false;
  bool studio = false;
};
// ctest lists each case by this (not a dump of the struct's bytes).
void PrintTo(const FaceCase& c, std::ostream* os) { *os << c.golden; }

class RenderGoldenFace : public ::testing::TestWithParam<FaceCase> {};

TEST_P(RenderGoldenFace, MatchesGolden) {
  const FaceCase& c = GetParam();
  const render::Image image = render_face(c.rig, c.params, c.view, c.wireframe, c.studio);
  expect_golden(image, c.golden,
                describe(c.rig, c.params, c.view) + (c.wireframe ? ", wireframe" : "") +
                    (c.studio ? ", studio look (occlusion baked)" : ""));
}

using V = render::ViewPreset;
INSTANTIATE_TEST_SUITE_P(
    BuiltinFaces, RenderGoldenFace,
    ::testing::Values(
        FaceCase{"actor_neutral_front", "actor", {}, V::front},
        FaceCase{"actor_neutral_three_quarter", "actor", {}, V::three_quarter},
        FaceCase{"actor_neutral_profile", "actor", {}, V::profile},
        FaceCase{"actor_jaw_open_smile",
                 "actor",
                 {{"jawOpen", 0.7}, {"mouthSmileLeft", 0.8}, {"mouthSmileRight", 0.8}},
                 V::front},
        FaceCase{"actor_blink_brows_up",
                 "actor",
                 {{"eyeBlinkLeft", 1.0}, {"eyeBlinkRight", 1.0}, {"browInnerUp", 1.0}},
                 V::three_quarter},
        FaceCase{"actor_wireframe_front", "actor", {}, V::front, true},
        // The compact ICT actor (rig/data/ict-actor), the default source face: skin, M_Lips,
        // sclera with a clear cornea over the iris, blended eyelashes, teeth and gums.
        FaceCase{"ict_actor_neutral_front", "ict-actor", {}, V::front},
        FaceCase{"ict_actor_jaw_open_smile",
                 "ict-actor",
                 {{"jawOpen", 0.7}, {"mouthSmileLeft", 0.8}, {"mouthSmileRight", 0.8}},
                 V::front},
        FaceCase{"ict_actor_blink_brows_up",
                 "ict-actor",
                 {{"eyeBlinkLeft", 1.0}, {"eyeBlinkRight", 1.0}, {"browInnerUp", 1.0}},
                 V::three_quarter},
        // The compact stylised ICT character (rig/data/ict-character), the default character:
        // its own skin, lips and irises, posed through builtin:character's control names.
        FaceCase{"ict_character_neutral_front", "ict-character", {}, V::front},
        FaceCase{"ict_character_neutral_three_quarter", "ict-character", {}, V::three_quarter},
        FaceCase{"ict_character_mouth_open_smile",
                 "ict-character",
                 {{"mouth_open", 0.8}, {"smile", 0.7}},
                 V::front},
        FaceCase{"ict_character_frown_brows_down",
                 "ict-character",
                 {{"smile", -0.8}, {"brows", -0.8}},
                 V::front},
        FaceCase{"ict_character_pucker_eyes_left",
                 "ict-character",
                 {{"pucker", 1.0}, {"eyes_x", 1.0}, {"brows", 0.8}},
                 V::three_quarter},
        FaceCase{"ict_character_blink_mouth_side",
                 "ict-character",
                 {{"blink_L", 1.0}, {"blink_R", 1.0}, {"mouth_side", 0.8}, {"sneer", 0.5}},
                 V::front},
        // The studio look, the commands' default, on the default character and source face.
        FaceCase{"ict_character_studio_neutral_front", "ict-character", {}, V::front, false, true},
        FaceCase{"ict_character_studio_neutral_three_quarter",
                 "ict-character",
                 {},
                 V::three_quarter,
                 false,
                 true},
        FaceCase{"ict_character_studio_mouth_open_smile",
                 "ict-character",
                 {{"mouth_open", 0.8}, {"smile", 0.7}},
                 V::front,
                 false,
                 true},
        FaceCase{"ict_actor_studio_jaw_open_smile",
                 "ict-actor",
                 {{"jawOpen", 0.7}, {"mouthSmileLeft", 0.8}, {"mouthSmileRight", 0.8}},
                 V::front,
                 false,
                 true},
        FaceCase{"character_neutral_front", "character", {}, V::front},
        FaceCase{"character_neutral_three_quarter", "character", {}, V::three_quarter},
        FaceCase{"character_neutral_profile", "character", {}, V::profile},
        FaceCase{"character_mouth_open_smile",
                 "character",
                 {{"mouth_open", 0.8}, {"smile", 0.7}},
                 V::front},
        FaceCase{"character_pucker_eyes_left",
                 "character",
                 {{"pucker", 1.0}, {"eyes_x", 1.0}, {"brows", -0.6}},
                 V::three_quarter}),
    [](const ::testing::TestParamInfo<FaceCase>& info) { return info.param.golden; });

TEST(RenderGolden, ComparisonFrameWithCaptionsAndCurves) {
  const Params source{{"jawOpen", 0.6}, {"mouthSmileLeft", 0.5}, {"mouthSmileRight", 0.5}};
  const render::Image actor = render_face("actor", source, V::front);
  const render::Image character =
      render_face("character", {{"mouth_open", 0.6}, {"smile", 0.5}}, V::front);
  render::CompositorOptions options;
  options.panel_width = kPanel;
  options.panel_height = kPanel;
  options.captions = {"source (actor)", "character: rls"};
  options.title = "rigmap golden";
  render::CurveSet curves;
  curves.names = {"jawOpen", "mouth_open"};
  for (int k = 0; k < 2; ++k) {
    curves.values.emplace_back();
    for (int i = 0; i < 60; ++i)
      curves.values.back().push_back(0.6f * std::sin(i * 0.1f + k) * std::sin(i * 0.1f + k));
  }
  const render::Compositor compositor(options, &curves);
  render::Image frame;
  compositor.compose({&actor, &character}, {42, 42 / 30.0, 30.0, false}, 42, frame);
  expect_golden(
      frame, "comparison_frame",
      "tests/render_golden_test.cpp: compositor, actor jawOpen 0.6 + smile 0.5 | character "
      "mouth_open 0.6 smile 0.5, frame 42 at 30 fps, curve cursor 42/60");
}

TEST(RenderGolden, TruthAndErrorViews) {
  // The built-in character: the truth opens the mouth and smiles; "rls" opens it less, "svr"
  // smiles less and raises the brows. Three frames; the scale comes from all three (automatic).
  const rig::Rig& character = builtin("character");
  retarget::Sequence truth;
  truth.channels = {"mouth_open", "smile", "brows"};
  truth.values.resize(3, 3);
  truth.values << 0.0, 0.0, 0.0, 0.4, 0.3, 0.0, 0.8, 0.6, 0.0;
  truth.frames = {0, 1, 2};
  retarget::Sequence rls = truth, svr = truth;
  rls.values.col(0) *= 0.5;
  svr.values.col(1) *= 0.2;
  svr.values.col(2).setConstant(0.4);
  const auto panel = [&](const std::string& caption, const retarget::Sequence& track) {
    render::ClipPanel p;
    p.caption = caption;
    p.rig = &character;
    p.parameters = rig::bind_track(track, character, caption).parameters;
    return p;
  };
  render::ClipOptions options;
  options.panel_width = options.panel_height = 128;
  std::vector<render::ClipPanel> panels = render::truth_error_panels(
      {}, panel("truth", truth), {panel("rls", rls), panel("svr", svr)}, options);
  render::ClipRenderer clip(gl().context, std::move(panels), render::timeline_of(truth), options);
  expect_golden(clip.render_frame(2, 2), "truth_error_views",
                "tests/render_golden_test.cpp: builtin:character at 128x128, truth | rls "
                "(mouth_open x0.5) | svr (smile x0.2, brows 0.4), error views on an automatic "
                "scale (" +
                    std::to_string(clip.error_scale_mm()) + " mm), frame 2 of 3");
}

// The ICT-FaceKit neutral as its materials table paints it (rig/materials.h): skin, lips,
// sclera with a clear cornea over the iris, blended eyelashes, no eye cards. Only the neutral
// OBJ is read (no shapes), so it is fast.
class RenderGoldenIct : public ::testing::TestWithParam<render::ViewPreset> {};

TEST_P(RenderGoldenIct, MatchesGolden) {
  const std::string obj = std::string(RIGMAP_SHARED_DATA) + "/ict-facekit/generic_neutral_mesh.obj";
  if (!fs::exists(obj)) GTEST_SKIP() << "ICT-FaceKit is not in ../shared/data (" << obj << ")";
  static const rig::Mesh neutral = rig::read_mesh(obj);
  render::CameraOptions camera_options;
  camera_options.view = GetParam();
  const render::Camera camera = render::frame_camera(neutral, 1.0f, camera_options);
  gl().renderer.set_topology(neutral);
  const render::Image image = gl().renderer.render(neutral, camera, render::Look{});
  const std::string view = render::view_preset_name(GetParam());
  std::string name = "ict_head_" + view;
  std::replace(name.begin(), name.end(), '-', '_');
  expect_golden(
      image, name,
      "tests/render_golden_test.cpp: ../shared/data/ict-facekit/generic_neutral_mesh.obj, "
      "view " +
          view + ", " + std::to_string(kPanel) + "x" + std::to_string(kPanel) + " 4x MSAA");
}

INSTANTIATE_TEST_SUITE_P(Ict, RenderGoldenIct, ::testing::Values(V::front, V::three_quarter),
                         [](const ::testing::TestParamInfo<render::ViewPreset>& info) {
                           std::string n = render::view_preset_name(info.param);
                           std::replace(n.begin(), n.end(), '-', '_');
                           return n;
                         });

TEST(RenderGolden, ContactSheet) {
  std::vector<render::Image> tiles;
  std::vector<std::string> captions;
  const double opens[] = {0.0, 0.3, 0.6, 0.9};
  for (int i = 0; i < 4; ++i) {
    render::Image full =
        render_face("character", {{"mouth_open", opens[i]}, {"smile", 0.25 * i}}, V::front);
    render::Image small;
    render::fit_image(full, 128, 128, {0, 0, 0}, small);
    tiles.push_back(small);
    captions.push_back("frame " + std::to_string(i * 10));
  }
  render::ContactSheetOptions options;
  options.columns = 2;
  options.title = "character, mouth_open 0 .. 0.9";
  expect_golden(render::make_contact_sheet(tiles, captions, options), "contact_sheet",
                "tests/render_golden_test.cpp: 4 character frames fitted to 128x128, 2 columns");
}

// The helper itself, on a scratch golden folder.
class RenderGoldenHelper : public ::testing::Test {
 protected:
  void SetUp() override {
    // ctest runs tests in parallel processes: each test gets its own folder.
    dir_ = render_test::output_dir(std::string("golden_helper/") +
                                   ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    options_.golden_dir = dir_ + "/golden";
    options_.output_dir = dir_ + "/out";
    options_.renderer = "test renderer A";
    options_.made_by = "RenderGoldenHelper";
  }
  render::Image gradient() {
    render::Image image(50, 40);
    for (int y = 0; y < 40; ++y)
      for (int x = 0; x < 50; ++x) image.pixel(x, y)[0] = static_cast<uint8_t>(x * 5);
    return image;
  }
  std::string dir_;
  render::GoldenOptions options_;
};

TEST_F(RenderGoldenHelper, MissingFailsUnlessUpdating) {
  const render::Image image = gradient();
  EXPECT_FALSE(render::check_golden(image, "g", options_).passed);
  EXPECT_FALSE(fs::exists(options_.golden_dir + "/g.png"));
  options_.update = true;
  const auto created = render::check_golden(image, "g", options_);
  EXPECT_TRUE(created.passed && created.updated);
  std::ifstream meta(options_.golden_dir + "/g.json");
  const std::string text((std::istreambuf_iterator<char>(meta)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("test renderer A"), std::string::npos);
  EXPECT_NE(text.find("RenderGoldenHelper"), std::string::npos);
  options_.update = false;
  const auto same = render::check_golden(image, "g", options_);
  EXPECT_TRUE(same.passed);
  EXPECT_TRUE(same.exact_tier);
}

TEST_F(RenderGoldenHelper, ExactTierFailsOnOneLevelAndWritesDiff) {
  options_.update = true;
  render::Image image = gradient();
  ASSERT_TRUE(render::check_golden(image, "g", options_).passed);
  options_.update = false;
  image.pixel(7, 9)[1] += 1;  // one channel of one pixel, one level
  const auto r = render::check_golden(image, "g", options_);
  EXPECT_FALSE(r.passed) << r.message;
  EXPECT_TRUE(r.exact_tier);
  EXPECT_EQ(r.max_x, 7);
  EXPECT_EQ(r.max_y, 9);
  EXPECT_NEAR(r.max_error, 1.0 / 255.0, 1e-6);
  EXPECT_NEAR(r.fail_share, 1.0 / (50 * 40), 1e-9);
  EXPECT_NE(r.message.find("(7, 9)"), std::string::npos) << r.message;
  for (const char* kind : {"actual", "expected", "diff"}) {
    EXPECT_TRUE(fs::exists(options_.output_dir + "/g." + std::string(kind) + ".png")) << kind;
  }
  const render::Image diff = render::read_image(options_.output_dir + "/g.diff.png");
  EXPECT_EQ(diff.pixel(7, 9)[1], 16);  // |a - b| x 16
  EXPECT_EQ(diff.pixel(8, 9)[1], 0);
}

TEST_F(RenderGoldenHelper, LooseTierOnAnotherRenderer) {
  options_.update = true;
  render::Image image = gradient();
  ASSERT_TRUE(render::check_golden(image, "g", options_).passed);
  options_.update = false;
  options_.renderer = "test renderer B";
  // Small differences (below 0.016) everywhere, and 15 pixels (< 1% of 2000) far off: passes.
  for (auto& v : image.pixels) v = static_cast<uint8_t>(std::min(255, v + 3));
  for (int i = 0; i < 15; ++i) image.pixel(i, 0)[2] = 200;
  auto r = render::check_golden(image, "g", options_);
  EXPECT_TRUE(r.passed) << r.message;
  EXPECT_FALSE(r.exact_tier);
  // 25 pixels (1.25%) far off: fails.
  for (int i = 0; i < 25; ++i) image.pixel(i, 1)[2] = 200;
  r = render::check_golden(image, "g", options_);
  EXPECT_FALSE(r.passed) << r.message;
  EXPECT_NEAR(r.fail_share, 40.0 / 2000.0, 1e-9);
}

TEST_F(RenderGoldenHelper, UpdateRewritesOnlyFailing) {
  options_.update = true;
  const render::Image a = gradient();
  render::Image b = gradient();
  b.pixel(0, 0)[0] = 99;
  ASSERT_TRUE(render::check_golden(a, "keep", options_).passed);
  ASSERT_TRUE(render::check_golden(a, "change", options_).passed);
  const auto keep_time = fs::last_write_time(options_.golden_dir + "/keep.png");
  // A passing golden is not rewritten; a failing one is, and then passes without update.
  const auto kept = render::check_golden(a, "keep", options_);
  EXPECT_FALSE(kept.updated);
  EXPECT_EQ(fs::last_write_time(options_.golden_dir + "/keep.png"), keep_time);
  const auto changed = render::check_golden(b, "change", options_);
  EXPECT_TRUE(changed.updated);
  options_.update = false;
  EXPECT_TRUE(render::check_golden(b, "change", options_).passed);
  EXPECT_FALSE(render::check_golden(a, "change", options_).passed);
  // A size change fails too.
  EXPECT_FALSE(render::check_golden(render::Image(10, 10), "keep", options_).passed);
}

}  // namespace
