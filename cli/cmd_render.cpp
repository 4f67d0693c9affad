// rigmap subcommands: render, compare, sheet.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "commands.h"
#include "frame_selection.h"
#include "progress.h"
#include "render/camera.h"
#include "render/compositor.h"
#include "render/frame_sink.h"
#include "render/gl_context.h"
#include "render/image_io.h"
#include "render/renderer.h"
#include "retarget/channel_names.h"
#include "retarget/sequence_io.h"
#include "rig/evaluator.h"
#include "rig/rig.h"
#include "rig/sequence_source.h"

namespace fs = std::filesystem;

namespace cli {

namespace {

struct ViewOptions {
  std::string size = "512x512";
  std::string view = "front";
  std::string gl = "osmesa";
  bool orthographic = false;
  bool wireframe = false;
  std::string data_root;
};

struct OutputOptions {
  std::string out_dir;
  std::string video;
  int png_compression = 1;
  int crf = 18;
  std::string preset = "veryfast";
  bool no_frames = false;
};

std::pair<int, int> parse_size(const std::string& text) {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X') ||
      w < 2 || h < 2 || w > 8192 || h > 8192) {
    throw UsageError("--size '" + text + "': expected WxH, e.g. 512x512 (2..8192)");
  }
  return {w, h};
}

// A rig driven by a parameter track: the track's channels bound to the rig's parameters by
// canonical name (retarget::bind_channels); unbound parameters keep their defaults.
struct DrivenRig {
  std::unique_ptr<rig::Rig> rig;
  retarget::Sequence track;
  Eigen::MatrixXd params;  // track frames x #P
};

DrivenRig load_driven(const std::string& rig_spec, const std::string& params_path,
                      const ViewOptions& view, const GlobalOptions& global) {
  DrivenRig d;
  rig::LoadOptions lo;
  lo.data_root = data_root_or_default(view.data_root);
  d.rig = std::make_unique<rig::Rig>(rig::load_rig(rig_spec, lo));
  d.track = rig::load_sequence(params_path);
  const auto& names = d.rig->parameter_names();
  const retarget::ChannelBinding b = retarget::bind_channels(d.track.channels, names);
  if (b.num_bound() == 0) {
    throw UsageError("no channel of " + params_path + " names a parameter of " + rig_spec +
                     (names.empty() ? "" : " (its parameters: " + names.front() + ", ...)"));
  }
  if (global.verbose) {
    std::fprintf(stderr, "rigmap: %s drives %d of %zu parameters of %s\n", params_path.c_str(),
                 b.num_bound(), names.size(), rig_spec.c_str());
  }
  const Eigen::VectorXd defaults = d.rig->default_parameters();
  d.params.resize(d.track.num_frames(), static_cast<Eigen::Index>(names.size()));
  for (int r = 0; r < d.track.num_frames(); ++r) {
    for (size_t p = 0; p < names.size(); ++p) {
      const int c = b.source_of_target[p];
      d.params(r, static_cast<Eigen::Index>(p)) = c >= 0 ? d.track.values(r, c) : defaults[p];
    }
  }
  return d;
}

render::CameraOptions camera_options(const ViewOptions& v) {
  render::CameraOptions co;
  try {
    co.view = render::parse_view_preset(v.view);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--view: ") + e.what());
  }
  co.perspective = !v.orthographic;
  return co;
}

render::GlBackend gl_backend(const std::string& name) {
  try {
    return render::parse_gl_backend(name);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--gl: ") + e.what());
  }
}

std::vector<int> selected_rows(const retarget::Sequence& s, const std::string& frames, int every) {
  FrameSelection sel;
  if (!frames.empty()) parse_frame_range(frames, sel);
  if (every < 1) throw UsageError("--every must be >= 1");
  sel.every = every;
  std::vector<int> rows = select_rows(s.frames, sel);
  if (rows.empty()) throw UsageError("--frames " + frames + ": selects no frame of the track");
  return rows;
}

// The sinks of a clip: frames (threaded PNG/EXR/JPEG writer) and optionally an MP4.
struct Sinks {
  std::unique_ptr<render::FrameSink> frames, video;
  void write(const render::Image& image, int64_t frame) {
    if (frames) frames->write(image, frame);
    if (video) video->write(image, frame);
  }
  void finish() {
    if (frames) frames->finish();
    if (video) video->finish();
  }
};

Sinks make_sinks(const OutputOptions& o, int width, int height, double fps, int every) {
  Sinks s;
  if (!o.no_frames) {
    render::ImageSequenceOptions so;
    so.directory = o.out_dir;
    so.write.png_compression = o.png_compression;
    s.frames = render::make_threaded_sink(render::make_image_sequence_sink(so));
  }
  if (!o.video.empty()) {
    const fs::path parent = fs::path(o.video).parent_path();
    if (!parent.empty()) fs::create_directories(parent);
    render::VideoOptions vo;
    vo.path = o.video;
    // --every N keeps real time: the video runs at the source's rate divided by N.
    vo.fps = render::fps_to_rational(fps / every);
    vo.crf = o.crf;
    vo.preset = o.preset;
    s.video = render::make_threaded_sink(render::make_video_sink(width, height, vo));
  }
  return s;
}

void add_view_flags(CLI::App* cmd, ViewOptions& v) {
  cmd->add_option("--size", v.size, "Panel size WxH")->capture_default_str();
  cmd->add_option("--view", v.view, "front, three-quarter or profile")->capture_default_str();
  cmd->add_option("--gl", v.gl, "Offscreen GL: osmesa or egl")->capture_default_str();
  cmd->add_flag("--ortho", v.orthographic, "Orthographic camera");
  cmd->add_flag("--wireframe", v.wireframe, "Overlay the triangle edges");
  cmd->add_option("--data-root", v.data_root, "Folder for data: paths in rig descriptions");
}

void add_output_flags(CLI::App* cmd, OutputOptions& o) {
  cmd->add_option("-o,--output", o.out_dir, "Folder for frame_%05d.png")->required();
  cmd->add_option("--video", o.video, "Also write an H.264 MP4");
  cmd->add_option("--png-compression", o.png_compression, "PNG zlib level 0..9")
      ->capture_default_str()
      ->check(CLI::Range(0, 9));
  cmd->add_option("--crf", o.crf, "x264 CRF")->capture_default_str()->check(CLI::Range(0, 51));
  cmd->add_option("--preset", o.preset, "x264 preset")->capture_default_str();
  cmd->add_flag("--no-frames", o.no_frames, "Write only the video");
}

// ---- render ----

struct RenderCommand {
  std::string rig, params, frames;
  int every = 1;
  ViewOptions view;
  OutputOptions out;
};

void run_render(const RenderCommand& c, const GlobalOptions& global) {
  const auto size = parse_size(c.view.size);
  const int w = size.first, h = size.second;
  DrivenRig d = load_driven(c.rig, c.params, c.view, global);
  const std::vector<int> rows = selected_rows(d.track, c.frames, c.every);
  render::GlContext gl(gl_backend(c.view.gl));
  if (global.verbose) std::fprintf(stderr, "rigmap: GL %s\n", gl.renderer_string().c_str());
  render::Renderer renderer(gl, {w, h, 4});
  const render::Camera camera =
      render::frame_camera(d.rig->neutral(), renderer.aspect(), camera_options(c.view));
  render::Look look;
  look.wireframe = c.view.wireframe;
  rig::Evaluator evaluator(*d.rig);
  Sinks sinks = make_sinks(c.out, w, h, d.track.fps, c.every);
  Progress progress("render", static_cast<int64_t>(rows.size()), global.quiet);
  render::Image image;
  for (size_t k = 0; k < rows.size(); ++k) {
    renderer.draw(evaluator.evaluate(d.params.row(rows[k]).transpose()), camera, look);
    renderer.read(image);
    sinks.write(image, d.track.frames[rows[k]]);
    progress.update(static_cast<int64_t>(k + 1));
  }
  sinks.finish();
  progress.finish();
}

// ---- compare ----

struct CompareCommand {
  std::string source, source_rig = "builtin:actor", frames;
  std::vector<std::string> panels, plot;
  int every = 1;
  ViewOptions view;
  OutputOptions out;
};

bool is_video_file(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char ch) { return std::tolower(ch); });
  return ext == ".mov" || ext == ".mp4" || ext == ".mkv" || ext == ".avi" || ext == ".m4v";
}

struct PanelSpec {
  std::string caption, rig, params;
};

PanelSpec parse_panel(const std::string& text) {
  // "caption=RIG:PARAMS"; RIG may itself hold ':' (builtin:character), so split at the last ':'.
  const size_t eq = text.find('=');
  const size_t colon = text.rfind(':');
  if (eq == std::string::npos || colon == std::string::npos || colon < eq || eq == 0 ||
      colon == eq + 1 || colon + 1 == text.size()) {
    throw UsageError("--panel '" + text +
                     "': expected caption=RIG:PARAMS, e.g. "
                     "\"rls=builtin:character:rls.csv\"");
  }
  return {text.substr(0, eq), text.substr(eq + 1, colon - eq - 1), text.substr(colon + 1)};
}

void run_compare(const CompareCommand& c, const GlobalOptions& global) {
  const auto size = parse_size(c.view.size);
  const int w = size.first, h = size.second;  // named (a lambda below captures them)
  if (c.panels.empty()) throw UsageError("compare: give at least one --panel caption=RIG:PARAMS");
  std::vector<PanelSpec> specs;
  for (const auto& p : c.panels) specs.push_back(parse_panel(p));
  std::vector<DrivenRig> driven;
  for (const auto& s : specs) driven.push_back(load_driven(s.rig, s.params, c.view, global));
  // The clip's frames are the first panel's track's.
  const retarget::Sequence& clip = driven.front().track;
  for (size_t i = 1; i < driven.size(); ++i) {
    if (driven[i].track.frames != clip.frames) {
      throw UsageError("--panel " + specs[i].caption + ": " + specs[i].params +
                       " has other frames than " + specs[0].params);
    }
  }
  const std::vector<int> rows = selected_rows(clip, c.frames, c.every);

  // The source: a video, a folder / pattern of images, or a performance shown on a rig.
  std::unique_ptr<render::VideoReader> video;
  std::string image_pattern;
  std::unique_ptr<DrivenRig> source_rig;
  std::string source_caption = "source";
  if (!c.source.empty()) {
    if (is_video_file(c.source)) {
      video = std::make_unique<render::VideoReader>(c.source);
      source_caption = "source video";
    } else if (fs::is_directory(c.source)) {
      image_pattern = (fs::path(c.source) / "frame_%05d.png").string();
    } else if (c.source.find('%') != std::string::npos) {
      image_pattern = c.source;
    } else {
      source_rig = std::make_unique<DrivenRig>(load_driven(c.source_rig, c.source, c.view, global));
      source_caption = "source: " + source_rig->rig->name;
    }
  }
  std::vector<std::string> captions;
  if (!c.source.empty()) captions.push_back(source_caption);
  for (const auto& s : specs) captions.push_back(s.caption);

  render::CurveSet curves;
  for (const auto& name : c.plot) {
    const int ch = driven.front().track.channel_index(name);
    if (ch < 0) throw UsageError("--plot " + name + ": not a channel of " + specs[0].params);
    curves.names.push_back(name);
    std::vector<float> v;
    for (int r : rows) v.push_back(static_cast<float>(driven.front().track.values(r, ch)));
    curves.values.push_back(std::move(v));
  }
  render::CompositorOptions copt;
  copt.panel_width = w;
  copt.panel_height = h;
  copt.captions = captions;
  const render::Compositor compositor(copt, curves.names.empty() ? nullptr : &curves);

  render::GlContext gl(gl_backend(c.view.gl));
  if (global.verbose) std::fprintf(stderr, "rigmap: GL %s\n", gl.renderer_string().c_str());
  struct Panel {
    std::unique_ptr<render::Renderer> renderer;
    std::unique_ptr<rig::Evaluator> evaluator;
    render::Camera camera;
    const DrivenRig* rig = nullptr;
    render::Image image;
  };
  const render::CameraOptions co = camera_options(c.view);
  std::vector<Panel> panels;
  auto add_rig_panel = [&](const DrivenRig& d) {
    Panel p;
    p.renderer = std::make_unique<render::Renderer>(gl, render::RendererOptions{w, h, 4});
    p.evaluator = std::make_unique<rig::Evaluator>(*d.rig);
    p.camera = render::frame_camera(d.rig->neutral(), p.renderer->aspect(), co);
    p.rig = &d;
    panels.push_back(std::move(p));
  };
  if (!c.source.empty()) {
    if (source_rig) {
      add_rig_panel(*source_rig);
    } else {
      panels.emplace_back();
    }
  }
  for (const auto& d : driven) add_rig_panel(d);
  render::Look look;
  look.wireframe = c.view.wireframe;

  Sinks sinks = make_sinks(c.out, compositor.width(), compositor.height(), clip.fps, c.every);
  Progress progress("compare", static_cast<int64_t>(rows.size()), global.quiet);
  std::vector<const render::Image*> ptrs(panels.size());
  render::Image frame;
  for (size_t k = 0; k < rows.size(); ++k) {
    const int row = rows[k];
    const int64_t number = clip.frames[row];
    for (size_t i = 0; i < panels.size(); ++i) {
      Panel& p = panels[i];
      ptrs[i] = &p.image;
      if (p.rig) {
        const int r = p.rig->track.row_of_frame(number);
        if (r < 0) {
          p.image = render::Image();
          continue;
        }
        p.renderer->draw(p.evaluator->evaluate(p.rig->params.row(r).transpose()), p.camera, look);
        p.renderer->read(p.image);
      } else if (video) {
        if (!video->read_frame(row, p.image)) p.image = render::Image();
      } else {
        const std::string file = render::format_frame_name(image_pattern, number);
        p.image = fs::exists(file) ? render::read_image(file) : render::Image();
      }
    }
    render::FrameLabel label;
    label.frame = number;
    label.seconds = clip.timecodes.empty() ? number / clip.fps : clip.timecodes[row];
    label.fps = clip.fps;
    compositor.compose(ptrs, label, static_cast<int>(k), frame);
    sinks.write(frame, number);
    progress.update(static_cast<int64_t>(k + 1));
  }
  sinks.finish();
  progress.finish();
}

// ---- sheet ----

struct SheetCommand {
  std::string rig, params, output, at, title;
  int count = 8, columns = 4;
  ViewOptions view;
};

void run_sheet(const SheetCommand& c, const GlobalOptions& global) {
  const auto size = parse_size(c.view.size);
  const int w = size.first, h = size.second;
  DrivenRig d = load_driven(c.rig, c.params, c.view, global);
  std::vector<int> rows;
  if (!c.at.empty()) {
    size_t start = 0;
    while (start <= c.at.size()) {
      const size_t end = std::min(c.at.find(',', start), c.at.size());
      const std::string item = c.at.substr(start, end - start);
      char* stop = nullptr;
      const long long f = std::strtoll(item.c_str(), &stop, 10);
      if (item.empty() || *stop != '\0')
        throw UsageError("--at '" + c.at + "': expected frames like 0,10,20");
      const int r = d.track.row_of_frame(f);
      if (r < 0) throw UsageError("--at: " + c.params + " has no frame " + item);
      rows.push_back(r);
      start = end + 1;
    }
  } else {
    const int n = std::max(1, std::min(c.count, d.track.num_frames()));
    for (int k = 0; k < n; ++k) {
      rows.push_back(
          n == 1 ? 0
                 : static_cast<int>(std::lround(double(k) * (d.track.num_frames() - 1) / (n - 1))));
    }
  }
  render::GlContext gl(gl_backend(c.view.gl));
  render::Renderer renderer(gl, {w, h, 4});
  const render::Camera camera =
      render::frame_camera(d.rig->neutral(), renderer.aspect(), camera_options(c.view));
  render::Look look;
  look.wireframe = c.view.wireframe;
  rig::Evaluator evaluator(*d.rig);
  std::vector<render::Image> tiles;
  std::vector<std::string> captions;
  for (int r : rows) {
    renderer.draw(evaluator.evaluate(d.params.row(r).transpose()), camera, look);
    tiles.emplace_back();
    renderer.read(tiles.back());
    captions.push_back("frame " + std::to_string(d.track.frames[r]));
  }
  render::ContactSheetOptions so;
  so.columns = c.columns;
  so.title = c.title;
  render::write_image(render::make_contact_sheet(tiles, captions, so), c.output);
  if (!global.quiet)
    std::fprintf(stderr, "rigmap: wrote %s (%zu frames)\n", c.output.c_str(), rows.size());
}

}  // namespace

void add_render_commands(CLI::App& app, const GlobalOptions& global) {
  {
    auto c = std::make_shared<RenderCommand>();
    CLI::App* cmd = app.add_subcommand(
        "render", "Render a rig driven by a parameter track: frame_%05d.png and an optional MP4");
    cmd->add_option("--rig", c->rig, "Rig: *.rig.json, an OBJ folder, builtin:actor|character")
        ->required();
    cmd->add_option("--params", c->params, "Parameter track (CSV, Live Link Face, .anim)")
        ->required();
    cmd->add_option("--frames", c->frames, "Frame range A-B (frame numbers)");
    cmd->add_option("--every", c->every, "Every Nth frame")->capture_default_str();
    add_view_flags(cmd, c->view);
    add_output_flags(cmd, c->out);
    cmd->callback([c, &global] { run_render(*c, global); });
  }
  {
    auto c = std::make_shared<CompareCommand>();
    CLI::App* cmd = app.add_subcommand(
        "compare", "Render a comparison clip: the source beside one panel per method");
    cmd->add_option(
        "--source", c->source,
        "Source: a performance (shown on --source-rig), a frame folder or pattern, or a "
        "video (.mov, .mp4)");
    cmd->add_option("--source-rig", c->source_rig, "Rig that shows a source performance")
        ->capture_default_str();
    cmd->add_option("--panel", c->panels, "caption=RIG:PARAMS (repeat for each method)")
        ->required();
    cmd->add_option("--plot", c->plot, "Channels of the first panel's track to plot")
        ->delimiter(',');
    cmd->add_option("--frames", c->frames, "Frame range A-B");
    cmd->add_option("--every", c->every, "Every Nth frame")->capture_default_str();
    add_view_flags(cmd, c->view);
    add_output_flags(cmd, c->out);
    cmd->callback([c, &global] { run_compare(*c, global); });
  }
  {
    auto c = std::make_shared<SheetCommand>();
    c->view.size = "256x256";
    CLI::App* cmd = app.add_subcommand("sheet", "A contact sheet: chosen frames tiled in one PNG");
    cmd->add_option("--rig", c->rig, "Rig")->required();
    cmd->add_option("--params", c->params, "Parameter track")->required();
    cmd->add_option("-o,--output", c->output, "Sheet image (.png, .jpg, .exr)")->required();
    cmd->add_option("--at", c->at, "Frames to show, e.g. 0,10,20 (default: --count spread)");
    cmd->add_option("--count", c->count, "Frames spread evenly over the track")
        ->capture_default_str();
    cmd->add_option("--columns", c->columns, "Tiles per row")->capture_default_str();
    cmd->add_option("--title", c->title, "Title line");
    add_view_flags(cmd, c->view);
    cmd->callback([c, &global] { run_sheet(*c, global); });
  }
}

}  // namespace cli
