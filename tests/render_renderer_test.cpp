// Renderer: context creation, drawing, framing, readback, determinism across LP_NUM_THREADS.
#include <dlfcn.h>
#include <gtest/gtest.h>
#include <link.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>

#include "base/error.h"
#include "render/camera.h"
#include "render/gl_context.h"
#include "render/image_io.h"
#include "render/renderer.h"
#include "render_test_util.h"

namespace {

const render::Color kBackground{0.1f, 0.2f, 0.3f};

render::Look test_look() {
  render::Look look;
  look.background = kBackground;
  return look;
}

bool is_background(const render::Image& image, int x, int y) {
  const uint8_t* p = image.pixel(x, y);
  // GL's float -> unorm conversion may round a .5 either way: allow one step.
  for (int c = 0; c < 3; ++c) {
    if (std::abs(int{p[c]} - int{render::to_byte(kBackground[c])}) > 1) return false;
  }
  return true;
}

// The bounding box of non-background pixels: {x0, y0, x1, y1} (inclusive), or -1s.
std::array<int, 4> foreground_box(const render::Image& image) {
  std::array<int, 4> box{image.width, image.height, -1, -1};
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      if (!is_background(image, x, y)) {
        box[0] = std::min(box[0], x);
        box[1] = std::min(box[1], y);
        box[2] = std::max(box[2], x);
        box[3] = std::max(box[3], y);
      }
    }
  }
  return box;
}

TEST(RenderContext, OsmesaReportsCoreProfile) {
  render::GlContext gl(render::GlBackend::osmesa);
  EXPECT_FALSE(gl.renderer().empty());
  EXPECT_NE(gl.version().find("Core Profile"), std::string::npos) << gl.version();
  EXPECT_NE(gl.renderer_string().find(gl.renderer()), std::string::npos);
  EXPECT_NE(gl.get_proc_address("glDrawElements"), nullptr);
}

// Marks every shared object loaded now as never to be unloaded. eglTerminate makes Mesa dlclose
// its DRI driver, whose globals hold the driver's per-process allocations; once unmapped, those
// allocations look leaked to LeakSanitizer, from an "<unknown module>" that no suppression can
// name. Kept resident, they stay reachable, and the test still checks rigmap's own EGL code.
void keep_loaded_libraries_resident() {
  dl_iterate_phdr(
      [](dl_phdr_info* info, size_t, void*) {
        if (info->dlpi_name && info->dlpi_name[0] != '\0') {
          dlopen(info->dlpi_name, RTLD_LAZY | RTLD_NOLOAD | RTLD_NODELETE);
        }
        return 0;
      },
      nullptr);
}

TEST(RenderContext, EglSurfacelessOrClearError) {
  try {
    render::GlContext gl(render::GlBackend::egl);
    keep_loaded_libraries_resident();
    EXPECT_FALSE(gl.renderer().empty());
    render::Renderer renderer(gl, {64, 64, 4});
    const rig::Mesh head = render_test::make_head(12, 16);
    const auto camera = render::frame_camera(head, 1.0f);
    const render::Image image = renderer.render(head, camera, test_look());
    EXPECT_FALSE(is_background(image, 32, 32));
  } catch (const std::runtime_error& e) {
    // Where EGL cannot start, the message must say what failed and what to install.
    const std::string what = e.what();
    EXPECT_NE(what.find("egl"), std::string::npos) << what;
    EXPECT_NE(what.find("install"), std::string::npos) << what;
    GTEST_SKIP() << "EGL unavailable here: " << what;
  }
}

TEST(RenderContext, BackendNames) {
  EXPECT_EQ(render::parse_gl_backend("osmesa"), render::GlBackend::osmesa);
  EXPECT_EQ(render::parse_gl_backend("egl"), render::GlBackend::egl);
  EXPECT_THROW(render::parse_gl_backend("glx"), rigmap::InputError);
  EXPECT_EQ(render::parse_view_preset("three-quarter"), render::ViewPreset::three_quarter);
  EXPECT_THROW(render::parse_view_preset("top"), rigmap::InputError);
}

TEST(Renderer, DrawsCentredFramedHeadWithMaterials) {
  render::GlContext gl;
  render::Renderer renderer(gl, {160, 120, 4});
  EXPECT_EQ(renderer.samples(), 4);
  const rig::Mesh head = render_test::make_head();
  const auto camera = render::frame_camera(head, renderer.aspect());
  render::Image image;
  renderer.draw(head, camera, test_look());
  renderer.read(image);
  ASSERT_EQ(image.width, 160);
  render::write_image(image, render_test::output_dir("renderer") + "/framed_head.png");
  ASSERT_EQ(image.height, 120);
  // Framed: the head fills most of the height, is centred and does not touch the border.
  const auto box = foreground_box(image);
  EXPECT_GT(box[1], 0);
  EXPECT_LT(box[3], 119);
  EXPECT_GT(box[3] - box[1], 0.7 * 120);
  EXPECT_NEAR(0.5 * (box[0] + box[2]), 79.5, 2.0);
  EXPECT_NEAR(0.5 * (box[1] + box[3]), 59.5, 2.0);
  // The corners are background; the eyes (material 1) are dark blue, the skin warm.
  EXPECT_TRUE(is_background(image, 0, 0));
  EXPECT_TRUE(is_background(image, 159, 119));
  // Project the left eye centre (-0.28, 0.2, 0.74) through the camera.
  Eigen::Vector4f clip = camera.projection * camera.view * Eigen::Vector4f(-0.28f, 0.2f, 0.74f, 1);
  const int ex = static_cast<int>((clip.x() / clip.w() * 0.5f + 0.5f) * 160);
  const int ey = static_cast<int>((0.5f - clip.y() / clip.w() * 0.5f) * 120);
  const uint8_t* e = image.pixel(ex, ey);
  EXPECT_GT(e[2], e[0]) << "eye pixel at " << ex << "," << ey;
  Eigen::Vector4f cheek = camera.projection * camera.view * Eigen::Vector4f(0.3f, -0.35f, 0.6f, 1);
  const int cx = static_cast<int>((cheek.x() / cheek.w() * 0.5f + 0.5f) * 160);
  const int cy = static_cast<int>((0.5f - cheek.y() / cheek.w() * 0.5f) * 120);
  const uint8_t* s = image.pixel(cx, cy);
  EXPECT_GT(s[0], s[2]) << "skin pixel at " << cx << "," << cy;
  // Rows are flipped to top-first: the top of the head is near the top of the image, and a
  // vertex high on the head projects to a non-background pixel in the upper half.
  EXPECT_LT(ey, 60);
}

// The head's eyes (material 1) in front of the skin: drawn, hidden, half blended, or painted
// clear at their vertices; the pixel at the left eye's centre shows which.
TEST(Renderer, HiddenBlendedAndPaintedParts) {
  render::GlContext gl;
  render::Renderer renderer(gl, {96, 96, 4});
  rig::Mesh head = render_test::make_head();
  const auto camera = render::frame_camera(head, 1.0f);
  Eigen::Vector4f clip = camera.projection * camera.view * Eigen::Vector4f(-0.28f, 0.2f, 0.74f, 1);
  const int ex = static_cast<int>((clip.x() / clip.w() * 0.5f + 0.5f) * 96);
  const int ey = static_cast<int>((0.5f - clip.y() / clip.w() * 0.5f) * 96);
  auto eye_pixel = [&](const rig::Mesh& mesh) {
    renderer.set_topology(mesh);
    const render::Image image = renderer.render(mesh, camera, test_look());
    const uint8_t* p = image.pixel(ex, ey);
    return std::array<int, 3>{p[0], p[1], p[2]};
  };
  const auto drawn = eye_pixel(head);
  EXPECT_GT(drawn[2], drawn[0]);  // the dark blue eye
  head.materials[1].visible = false;
  const auto hidden = eye_pixel(head);
  EXPECT_GT(hidden[0], hidden[2]);  // the skin behind it
  head.materials[1].visible = true;
  head.materials[1].opacity = 0.5f;
  const auto half = eye_pixel(head);
  for (int k = 0; k < 3; ++k) {
    EXPECT_GT(half[k], std::min(drawn[k], hidden[k]) - 2) << k;
    EXPECT_LT(half[k], std::max(drawn[k], hidden[k]) + 2) << k;
  }
  EXPECT_GT(std::abs(half[0] - drawn[0]), 10);
  EXPECT_GT(std::abs(half[0] - hidden[0]), 10);
  // Opaque again, but every eye vertex painted clear: the skin shows, as when hidden.
  head.materials[1].opacity = 1.0f;
  head.vertex_tint.assign(head.trimesh.n_vertices(), {1.0f, 1.0f, 1.0f, 1.0f});
  for (const auto f : head.trimesh.faces())
    if (head.face_material[static_cast<size_t>(f.idx())] == 1)
      for (const auto v : head.trimesh.fv_range(f)) head.vertex_tint[v.idx()][3] = 0.0f;
  EXPECT_EQ(eye_pixel(head), hidden);
  // A tint of the wrong size is refused.
  head.vertex_tint.pop_back();
  EXPECT_THROW(renderer.set_topology(head), std::invalid_argument);
}

TEST(Renderer, ViewsDiffer) {
  render::GlContext gl;
  render::Renderer renderer(gl, {96, 96, 4});
  const rig::Mesh head = render_test::make_head();
  std::vector<render::Image> images;
  for (auto view : {render::ViewPreset::front, render::ViewPreset::three_quarter,
                    render::ViewPreset::profile}) {
    render::CameraOptions options;
    options.view = view;
    images.push_back(renderer.render(head, render::frame_camera(head, 1.0f, options), test_look()));
  }
  EXPECT_NE(images[0].pixels, images[1].pixels);
  EXPECT_NE(images[1].pixels, images[2].pixels);
  // Front view is left-right symmetric up to lighting; the profile is not centred on the eyes:
  // in profile, the nose (at +Z) points to the image's right.
  const auto box = foreground_box(images[2]);
  EXPECT_GT(box[2] - box[0], 10);
}

TEST(Renderer, PerFrameUploadChangesImageAndWireframeOverlays) {
  render::GlContext gl;
  render::Renderer renderer(gl, {96, 96, 4});
  rig::Mesh head = render_test::make_head();
  const auto camera = render::frame_camera(head, 1.0f);  // framed on the neutral
  const render::Image neutral = renderer.render(head, camera, test_look());
  render_test::pose_head(head, 0.5f);
  const render::Image posed = renderer.render(head, camera, test_look());
  EXPECT_NE(neutral.pixels, posed.pixels);
  render::Look wire = test_look();
  wire.wireframe = true;
  const render::Image wired = renderer.render(head, camera, wire);
  render::write_image(wired, render_test::output_dir("renderer") + "/wireframe_head.png");
  EXPECT_NE(wired.pixels, posed.pixels);
  // The overlay blends colour only: the image stays opaque.
  for (size_t i = 3; i < wired.pixels.size(); i += 4) ASSERT_EQ(wired.pixels[i], 255) << i;
  // A mesh with another vertex count is refused until set_topology.
  const rig::Mesh coarse = render_test::make_head(8, 8);
  EXPECT_THROW(renderer.draw(coarse, camera, test_look()), std::invalid_argument);
  renderer.set_topology(coarse);
  EXPECT_NO_THROW(renderer.draw(coarse, camera, test_look()));
}

TEST(Renderer, RepeatableWithinProcess) {
  render::GlContext gl;
  render::Renderer renderer(gl, {128, 128, 4});
  const rig::Mesh head = render_test::make_head();
  const auto camera = render::frame_camera(head, 1.0f);
  const render::Image a = renderer.render(head, camera, test_look());
  const render::Image b = renderer.render(head, camera, test_look());
  EXPECT_EQ(a.pixels, b.pixels);
}

// Child half of the thread-count test: renders into the file named by the environment.
TEST(Renderer, DeterminismChild) {
  const char* out = std::getenv("RIGMAP_RENDER_CHILD_OUT");
  if (!out) GTEST_SKIP() << "runs only as a child of Renderer.IdenticalAcrossThreadCounts";
  render::GlContext gl;
  render::Renderer renderer(gl, {200, 200, 4});
  rig::Mesh head = render_test::make_head(48, 64);
  const auto camera = render::frame_camera(head, 1.0f);
  render::Look look = test_look();
  look.wireframe = true;
  render_test::pose_head(head, 0.3f);
  const render::Image image = renderer.render(head, camera, look);
  std::ofstream f(out, std::ios::binary);
  f.write(reinterpret_cast<const char*>(image.pixels.data()),
          static_cast<std::streamsize>(image.pixels.size()));
  ASSERT_TRUE(f.good());
}

std::string read_all(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

TEST(Renderer, IdenticalAcrossThreadCounts) {
  // llvmpipe reads LP_NUM_THREADS when its screen is created, once per process: run children.
  const std::string dir = render_test::output_dir("determinism");
  const std::string self = std::filesystem::read_symlink("/proc/self/exe").string();
  std::vector<std::string> outputs;
  for (const char* threads : {"1", "2", "3"}) {
    const std::string out = dir + "/threads_" + threads + ".rgba";
    std::remove(out.c_str());
    const std::string cmd = std::string("LP_NUM_THREADS=") + threads +
                            " RIGMAP_RENDER_CHILD_OUT='" + out + "' '" + self +
                            "' --gtest_filter=Renderer.DeterminismChild > /dev/null 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    outputs.push_back(read_all(out));
    ASSERT_EQ(outputs.back().size(), 200u * 200u * 4u) << out;
  }
  EXPECT_TRUE(outputs[0] == outputs[1]) << "LP_NUM_THREADS=1 and 2 differ";
  EXPECT_TRUE(outputs[0] == outputs[2]) << "LP_NUM_THREADS=1 and 3 differ";
}

}  // namespace
