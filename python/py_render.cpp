// rigmap.render, Comparison, line_plot, read_image, write_image: offscreen frames as H x W x 3
// uint8 arrays, drawn by the clip renderer exactly as `rigmap render` and `rigmap compare` draw
// them (render/clip.h; the options through pipeline/render_options.h).
#include <memory>
#include <mutex>
#include <utility>

#include "bindings.h"
#include "pipeline/comparison.h"
#include "pipeline/render_options.h"
#include "render/clip.h"
#include "render/image_io.h"
#include "render/plot.h"
#include "render/timeline.h"
#include "rig/bind.h"

namespace rigmap_python {

pipeline::LookOptions look_of(const py::object& size, const std::string& view, bool ortho,
                              bool wireframe, const std::string& style) {
  pipeline::LookOptions look;
  if (py::isinstance<py::int_>(size)) {
    look.width = look.height = size.cast<int>();
  } else {
    const auto wh = size.cast<std::pair<int, int>>();
    look.width = wh.first;
    look.height = wh.second;
  }
  try {
    look.view = render::parse_view_preset(view);
  } catch (const rigmap::InputError& e) {
    throw rigmap::InputError(std::string("view: ") + e.what());
  }
  try {
    look.style = render::parse_look_style(style);
  } catch (const rigmap::InputError& e) {
    throw rigmap::InputError(std::string("look: ") + e.what());
  }
  look.orthographic = ortho;
  look.wireframe = wireframe;
  return look;
}

namespace {

// One offscreen context per back end for render(), made on first use and kept for the process
// (never destroyed: a GL context torn down by static destructors after Python's own shutdown
// gains nothing). The mutex serializes its users once the GIL is released.
struct SharedContext {
  std::mutex mutex;
  std::unique_ptr<render::GlContext> gl;
};
SharedContext& shared_context(render::GlBackend backend) {
  static auto* contexts = new SharedContext[2];
  return contexts[backend == render::GlBackend::osmesa ? 0 : 1];
}

py::array_t<uint8_t> render_one(const py::object& rig_arg, const py::object& params,
                                const py::object& track_arg, const py::object& frame,
                                const py::object& size, const std::string& view, bool ortho,
                                bool wireframe, const std::string& gl, const std::string& look) {
  render::ClipOptions options = pipeline::clip_options(look_of(size, view, ortho, wireframe, look));
  options.compose = false;
  const render::GlBackend backend = pipeline::gl_backend(gl);
  const std::shared_ptr<const rig::Rig> r = rig_argument(rig_arg);
  std::vector<render::ClipPanel> panels(1);
  panels[0].rig = r.get();
  render::ClipTimeline timeline;
  int row = 0;
  if (!track_arg.is_none()) {  // a frame of a track, as `rigmap render --params TRACK`
    if (!params.is_none()) throw py::value_error("give params or track, not both");
    const auto track = sequence_argument(track_arg);
    const int64_t number = frame.is_none() ? track->sequence.frames.front() : frame.cast<int64_t>();
    row = track->sequence.row_of_frame(number);
    if (row < 0) {
      throw rigmap::InputError(track->name, "frame " + std::to_string(number),
                               "not a frame of the track");
    }
    panels[0].parameters = rig::bind_track(track->sequence, *r, track->name).parameters;
    timeline = render::timeline_of(track->sequence);
  } else {
    panels[0].parameters = parameter_argument(*r, params).transpose();
    timeline.frames = {0};
  }
  SharedContext& shared = shared_context(backend);
  py::gil_scoped_release release;
  std::lock_guard<std::mutex> lock(shared.mutex);
  if (!shared.gl) shared.gl = std::make_unique<render::GlContext>(backend);
  render::ClipRenderer clip(*shared.gl, std::move(panels), std::move(timeline), options);
  const render::Image& image = clip.render_frame(row, 0);
  py::gil_scoped_acquire acquire;
  return rgb_array(image.width, image.height, image.pixels.data());
}

render::Image image_from(const py::array_t<uint8_t, py::array::c_style | py::array::forcecast>& a) {
  if (a.ndim() != 3 || (a.shape(2) != 3 && a.shape(2) != 4)) {
    throw py::value_error("expected an H x W x 3 (or x 4) uint8 array");
  }
  render::Image image(static_cast<int>(a.shape(1)), static_cast<int>(a.shape(0)));
  const auto view = a.unchecked<3>();
  for (py::ssize_t y = 0; y < a.shape(0); ++y)
    for (py::ssize_t x = 0; x < a.shape(1); ++x) {
      uint8_t* p = image.pixel(static_cast<int>(x), static_cast<int>(y));
      for (py::ssize_t c = 0; c < a.shape(2); ++c) p[c] = view(y, x, c);
    }
  return image;
}

}  // namespace

py::array_t<uint8_t> rgb_array(int width, int height, const uint8_t* rgba) {
  py::array_t<uint8_t> out(
      {static_cast<py::ssize_t>(height), static_cast<py::ssize_t>(width), py::ssize_t{3}});
  uint8_t* to = out.mutable_data();
  const size_t pixels = static_cast<size_t>(width) * static_cast<size_t>(height);
  for (size_t i = 0; i < pixels; ++i)
    for (int c = 0; c < 3; ++c) to[3 * i + c] = rgba[4 * i + c];
  return out;
}

void bind_render(py::module_& m) {
  bind_comparison(m);
  m.def("render", &render_one, py::arg("rig"), py::arg("params") = py::none(), py::kw_only(),
        py::arg("track") = py::none(), py::arg("frame") = py::none(), py::arg("size") = 512,
        py::arg("view") = "front", py::arg("ortho") = false, py::arg("wireframe") = false,
        py::arg("gl") = "osmesa",
        py::arg("look") = render::look_style_name(render::kDefaultLookStyle),
        R"(One frame of a rig, offscreen, as an H x W x 3 uint8 array: the pixels `rigmap render`
writes for the same rig, parameters, size and view.

rig: a Rig or a spec. params: #P numbers, a dict {name: value} or None (the defaults); or
track= a Sequence / path with frame= a frame number (default its first). size: 512 or (W, H).
view: front, three-quarter or profile. gl: osmesa (the default) or egl. look: flat (the default)
or studio (with the mesh's baked ambient occlusion). Releases the GIL.)");

  m.def(
      "line_plot",
      [](const py::dict& series, const std::string& title, const std::string& x_label,
         const std::string& y_label, int width, int height) {
        std::vector<render::PlotSeries> lines;
        for (const auto& item : series) {
          render::PlotSeries line;
          line.name = item.first.cast<std::string>();
          const auto xy = item.second.cast<std::pair<std::vector<double>, std::vector<double>>>();
          line.x = xy.first;
          line.y = xy.second;
          lines.push_back(std::move(line));
        }
        render::PlotOptions options;
        options.title = title, options.x_label = x_label, options.y_label = y_label;
        options.width = width, options.height = height;
        options.y_from_zero = false;
        const render::Image image = render::line_plot(lines, options);
        return rgb_array(image.width, image.height, image.pixels.data());
      },
      py::arg("series"), py::arg("title") = "", py::arg("x_label") = "", py::arg("y_label") = "",
      py::arg("width") = 1100, py::arg("height") = 700,
      R"(A line plot drawn by rigmap itself (no matplotlib needed): series {name: (x, y)} -> H x W x 3
uint8, with axes, ticks, a legend and the title.)");
  m.def(
      "read_image",
      [](const Path& path) {
        render::Image image;
        {
          py::gil_scoped_release release;
          image = render::read_image(path);
        }
        return rgb_array(image.width, image.height, image.pixels.data());
      },
      py::arg("path"), "Any image OpenImageIO reads (PNG, EXR, JPEG) as H x W x 3 uint8.");
  m.def(
      "write_image",
      [](const py::array_t<uint8_t, py::array::c_style | py::array::forcecast>& pixels,
         const Path& path) {
        const render::Image image = image_from(pixels);
        py::gil_scoped_release release;
        render::write_image(image, path);
      },
      py::arg("image"), py::arg("path"),
      "Writes an H x W x 3 (or x 4) uint8 array as PNG, EXR or JPEG (by extension), atomically.");
}

}  // namespace rigmap_python
