// Error views (render/colormap.h, render/clip.h): the colour map is perceptually uniform in
// Oklab and runs dark to bright; an error view colours each vertex by its distance to the truth
// on one scale for the clip, with a legend.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "base/error.h"
#include "render/clip.h"
#include "render/colormap.h"
#include "render/compositor.h"
#include "rig/bind.h"
#include "rig/rig.h"

namespace {

double distance(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

TEST(RenderColormap, UniformStepsOfPerceivedColourFromDarkToBright) {
  std::vector<std::array<double, 3>> lab;
  for (int k = 0; k <= 255; ++k) {
    const render::Color c = render::error_color(k / 255.0);
    for (float v : c) {
      EXPECT_GE(v, 0.0f);
      EXPECT_LE(v, 1.0f);
    }
    lab.push_back(render::srgb_to_oklab(c));
  }
  // Dark purple to yellow, lightness rising at every step.
  EXPECT_NEAR(lab.front()[0], 0.27, 0.01);
  EXPECT_NEAR(lab.back()[0], 0.93, 0.01);
  const render::Color low = render::error_color(0.0), high = render::error_color(1.0);
  EXPECT_GT(low[2], low[1]);    // blue over green: purple
  EXPECT_GT(high[0], high[2]);  // red and green over blue: yellow
  EXPECT_GT(high[1], high[2]);
  double smallest = 1e9, largest = 0.0;
  for (size_t k = 1; k < lab.size(); ++k) {
    EXPECT_GT(lab[k][0], lab[k - 1][0]) << "step " << k;
    const double step = distance(lab[k - 1], lab[k]);
    smallest = std::min(smallest, step);
    largest = std::max(largest, step);
  }
  // Equal steps of Oklab difference (an sRGB clip of an out-of-gamut colour would show here).
  EXPECT_LT(largest / smallest, 1.05) << smallest << " .. " << largest;
  // Clamped outside [0, 1]; NaN is 0.
  EXPECT_EQ(render::error_color(-1.0), low);
  EXPECT_EQ(render::error_color(2.0), high);
  EXPECT_EQ(render::error_color(std::nan("")), low);
}

TEST(RenderColormap, NiceScales) {
  EXPECT_DOUBLE_EQ(render::nice_scale(0.7), 1.0);
  EXPECT_DOUBLE_EQ(render::nice_scale(1.0), 1.0);
  EXPECT_DOUBLE_EQ(render::nice_scale(1.2), 2.0);
  EXPECT_DOUBLE_EQ(render::nice_scale(2.2), 2.5);
  EXPECT_DOUBLE_EQ(render::nice_scale(3.0), 5.0);
  EXPECT_DOUBLE_EQ(render::nice_scale(6.0), 10.0);
  EXPECT_NEAR(render::nice_scale(0.031), 0.05, 1e-12);
  EXPECT_DOUBLE_EQ(render::nice_scale(0.0), 1.0);
}

// Adds `shape` to the rig with a control of its name driving it linearly (0..1).
void add_driven_shape(rig::Rig& rig, rig::Blendshape shape) {
  rig::Control control;
  control.name = shape.name;
  control.drives.push_back({shape.name, rig::Curve::linear(0.0, 0.0, 1.0, 1.0)});
  rig.shapes.push_back(std::move(shape));
  rig.controls.push_back(control);
  rig.index();
}

// The built-in character with a shape "shift" that moves every vertex by 1 mm (0.1 cm).
rig::Rig shifted_character() {
  rig::Rig rig = rig::load_rig("builtin:character");
  rig::Blendshape shift;
  shift.name = "shift";
  const size_t n = rig.neutral().trimesh.n_vertices();
  for (size_t v = 0; v < n; ++v) {
    shift.vertices.push_back(static_cast<uint32_t>(v));
    shift.deltas.emplace_back(0.06f, 0.08f, 0.0f);
  }
  add_driven_shape(rig, std::move(shift));
  return rig;
}

// Share of a pixel's colour in each channel (its chromaticity).
std::array<double, 3> chroma(const uint8_t* p) {
  const double sum = std::max(1.0, double(p[0]) + p[1] + p[2]);
  return {p[0] / sum, p[1] / sum, p[2] / sum};
}

// Checks that every pixel inside the face (its 3x3 neighbourhood off the background) above the
// legend has the chromaticity of `expected`: a lit version of one colour. Returns their count.
int expect_face_colour(const render::Image& image, const render::Color& background,
                       const render::Color& expected, int legend_top, const char* what) {
  const uint8_t bg[3] = {render::to_byte(background[0]), render::to_byte(background[1]),
                         render::to_byte(background[2])};
  const auto is_bg = [&](int x, int y) {
    const uint8_t* p = image.pixel(x, y);
    return std::abs(p[0] - bg[0]) + std::abs(p[1] - bg[1]) + std::abs(p[2] - bg[2]) < 6;
  };
  const uint8_t want[3] = {render::to_byte(expected[0]), render::to_byte(expected[1]),
                           render::to_byte(expected[2])};
  const auto target = chroma(want);
  int inside = 0, off = 0;
  for (int y = 1; y < legend_top - 1; ++y) {
    for (int x = 1; x + 1 < image.width; ++x) {
      bool interior = true;
      for (int dy = -1; dy <= 1 && interior; ++dy)
        for (int dx = -1; dx <= 1 && interior; ++dx) interior = !is_bg(x + dx, y + dy);
      if (!interior) continue;
      ++inside;
      const auto c = chroma(image.pixel(x, y));
      if (std::abs(c[0] - target[0]) + std::abs(c[1] - target[1]) + std::abs(c[2] - target[2]) >
          0.04)
        ++off;
    }
  }
  EXPECT_EQ(off, 0) << what << ": " << off << " of " << inside << " face pixels off the colour";
  return inside;
}

TEST(RenderErrorView, ColoursEachVertexByItsDistanceToTheTruth) {
  const rig::Rig rig = shifted_character();
  retarget::Sequence truth;
  truth.channels = {"mouth_open", "shift"};
  truth.values.resize(3, 2);
  truth.values << 0.0, 0.0, 0.5, 0.0, 1.0, 0.0;
  truth.frames = {0, 1, 2};
  retarget::Sequence shifted = truth;
  shifted.values.col(1).setOnes();  // every vertex 1 mm off the truth, every frame
  const auto parameters = [&](const retarget::Sequence& track) {
    return rig::bind_track(track, rig, "track").parameters;
  };
  render::ClipPanel truth_panel, exact, off;
  truth_panel.caption = "truth";
  exact.caption = "exact";
  off.caption = "off by 1 mm";
  for (render::ClipPanel* panel : {&truth_panel, &exact, &off}) panel->rig = &rig;
  truth_panel.parameters = exact.parameters = parameters(truth);
  off.parameters = parameters(shifted);

  render::ClipOptions options;
  options.panel_width = options.panel_height = 96;
  const std::vector<render::ClipPanel> panels =
      render::truth_error_panels({}, truth_panel, {exact, off}, options);
  ASSERT_EQ(panels.size(), 6u);  // truth, 2 methods; blank, 2 error views
  EXPECT_EQ(options.columns, 3);
  EXPECT_EQ(panels[4].caption, "error: exact");
  EXPECT_EQ(panels[5].error_of, 2);
  EXPECT_EQ(panels[5].error_against, 0);

  render::GlContext gl;
  {
    // Automatic scale: the largest distance over the clip (1 mm), made nice.
    const render::ClipRenderer automatic(gl, panels, render::timeline_of(truth), options);
    EXPECT_DOUBLE_EQ(automatic.error_scale_mm(), 1.0);
  }
  options.error.max_mm = 2.0;  // 1 mm is the middle of the scale
  options.compose = true;
  std::vector<render::ClipPanel> single = {panels[0], panels[2], panels[5]};
  single[2].error_of = 1;
  // One error view alone at its own size: the frame's panel 2 is exactly what it drew.
  render::ClipRenderer clip(gl, single, render::timeline_of(truth), options);
  EXPECT_DOUBLE_EQ(clip.error_scale_mm(), 2.0);
  const render::Image& frame = clip.render_frame(1, 1);
  render::CompositorOptions layout;
  layout.panel_width = layout.panel_height = 96;
  layout.captions = {"truth", "off by 1 mm", "error"};
  const render::Compositor compositor(layout);
  render::Image view(96, 96);
  for (int y = 0; y < 96; ++y) {
    std::copy(frame.pixel(compositor.panel_x(2), compositor.panel_y(2) + y),
              frame.pixel(compositor.panel_x(2), compositor.panel_y(2) + y) + 96 * 4,
              view.pixel(0, y));
  }
  // Legend: bar from 96 - 4 - 9 - 3 - 4 = 76 down.
  const int legend_top = 96 - 4 - 9 - 3 - 4;
  EXPECT_GT(expect_face_colour(view, options.error.background, render::error_color(0.5), legend_top,
                               "1 mm of 2"),
            500);
  // The legend bar runs the colour map from left to right.
  const uint8_t* left = view.pixel(4, legend_top + 1);
  const uint8_t* right = view.pixel(96 - 5, legend_top + 1);
  EXPECT_EQ(left[1], render::to_byte(render::error_color(0.0)[1]));
  EXPECT_EQ(right[1], render::to_byte(render::error_color(1.0)[1]));

  // The method equal to the truth: the colour of 0.
  std::vector<render::ClipPanel> zero = {panels[0], panels[1], panels[4]};
  zero[2].error_of = 1;
  render::ClipRenderer zero_clip(gl, zero, render::timeline_of(truth), options);
  const render::Image& zero_frame = zero_clip.render_frame(2, 2);
  for (int y = 0; y < 96; ++y) {
    std::copy(zero_frame.pixel(compositor.panel_x(2), compositor.panel_y(2) + y),
              zero_frame.pixel(compositor.panel_x(2), compositor.panel_y(2) + y) + 96 * 4,
              view.pixel(0, y));
  }
  EXPECT_GT(expect_face_colour(view, options.error.background, render::error_color(0.0), legend_top,
                               "0 mm"),
            500);
}

TEST(RenderErrorView, AFewFarVerticesDoNotSetTheScale) {
  // Every vertex 1 mm off the truth and 0.5% of them 100 mm more (stray vertices): the automatic
  // scale is the 99th percentile's, 1 mm; the far ones take its top colour.
  rig::Rig rig = shifted_character();
  rig::Blendshape spike;
  spike.name = "spike";
  const size_t n = rig.neutral().trimesh.n_vertices();
  for (size_t v = 0; v < n; v += 200) {
    spike.vertices.push_back(static_cast<uint32_t>(v));
    spike.deltas.emplace_back(0.0f, 0.0f, -10.0f);
  }
  add_driven_shape(rig, std::move(spike));
  retarget::Sequence truth;
  truth.channels = {"mouth_open", "shift", "spike"};
  truth.values = Eigen::MatrixXd::Zero(2, 3);
  truth.frames = {0, 1};
  retarget::Sequence off = truth;
  off.values.col(1).setOnes();
  off.values.col(2).setOnes();
  render::ClipPanel truth_panel, method;
  truth_panel.rig = method.rig = &rig;
  truth_panel.parameters = rig::bind_track(truth, rig, "truth").parameters;
  method.parameters = rig::bind_track(off, rig, "off").parameters;
  render::ClipOptions options;
  options.panel_width = options.panel_height = 32;
  const std::vector<render::ClipPanel> panels =
      render::truth_error_panels({}, truth_panel, {method}, options);
  render::GlContext gl;
  const render::ClipRenderer clip(gl, panels, render::timeline_of(truth), options);
  EXPECT_DOUBLE_EQ(clip.error_scale_mm(), 1.0);
  // Without the 1 mm everywhere, the 99th percentile is 0: the scale falls back to 1 mm too,
  // rather than 100.
  off.values.col(1).setZero();
  method.parameters = rig::bind_track(off, rig, "off").parameters;
  const render::ClipRenderer spikes_only(
      gl, render::truth_error_panels({}, truth_panel, {method}, options),
      render::timeline_of(truth), options);
  EXPECT_DOUBLE_EQ(spikes_only.error_scale_mm(), 1.0);
}

TEST(RenderErrorView, BadErrorViewsAreRefused) {
  const rig::Rig character = rig::load_rig("builtin:character");
  const rig::Rig actor = rig::load_rig("builtin:actor");
  render::GlContext gl;
  render::ClipTimeline timeline;
  timeline.frames = {0};
  std::vector<render::ClipPanel> panels(3);
  panels[0].rig = &character;
  panels[0].parameters = Eigen::MatrixXd::Zero(1, character.parameter_names().size());
  panels[1].rig = &actor;
  panels[1].parameters = Eigen::MatrixXd::Zero(1, actor.parameter_names().size());
  panels[2].error_of = 1;
  panels[2].error_against = 0;
  render::ClipOptions options;
  options.panel_width = options.panel_height = 32;
  // Another vertex count than the truth's: bad input (a truth on another rig).
  EXPECT_THROW(render::ClipRenderer(gl, panels, timeline, options), rigmap::InputError);
  // An error view of a panel after it, or of no rig.
  panels[1] = panels[0];
  panels[2].error_of = 2;
  EXPECT_THROW(render::ClipRenderer(gl, panels, timeline, options), std::invalid_argument);
  panels[2].error_of = 1;
  options.error.unit_mm = 0.0;
  EXPECT_THROW(render::ClipRenderer(gl, panels, timeline, options), rigmap::InputError);
}

}  // namespace
