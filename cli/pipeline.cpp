#include "pipeline.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>

#include "manifest.h"
#include "progress.h"
#include "render/camera.h"
#include "render/compositor.h"
#include "render/frame_sink.h"
#include "render/gl_context.h"
#include "render/image_io.h"
#include "render/renderer.h"
#include "retarget/channel_names.h"
#include "retarget/error.h"
#include "retarget/labelled_frames.h"
#include "retarget/model.h"
#include "retarget/model_io.h"
#include "retarget/select.h"
#include "retarget/sequence_io.h"
#include "retarget/suggest.h"
#include "rig/builtin_performance.h"
#include "rig/evaluator.h"
#include "rig/rig.h"
#include "rig/sequence_source.h"
#include "rigmap/atomic_file.h"

namespace cli {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr const char* kFramePattern = "frame_%05d.png";

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void say(const RunOptions& o, const std::string& line) {
  if (!o.global.quiet) std::fprintf(stderr, "%s\n", line.c_str());
}

// File-system-safe names for the methods' outputs: the method name, made unique by a suffix.
std::vector<std::string> method_slugs(const JobSpec& job) {
  std::vector<std::string> slugs;
  std::map<std::string, int> seen;
  for (const auto& m : job.methods) {
    const int n = ++seen[m.name];
    slugs.push_back(n == 1 ? m.name : m.name + "-" + std::to_string(n));
  }
  return slugs;
}

retarget::MethodOptions method_options(const JobMethod& m, bool& select_loo) {
  retarget::MethodOptions o = retarget::parse_method(m.name);
  select_loo = false;
  if (!m.options.is_object()) return o;
  const json& j = m.options;
  auto num = [&](const char* key, double& out) {
    if (j.contains(key)) out = j.at(key).get<double>();
  };
  auto integer = [&](const char* key, int& out) {
    if (j.contains(key)) out = j.at(key).get<int>();
  };
  try {
    num("alpha", o.alpha);
    num("beta", o.beta);
    num("gamma", o.gamma);
    num("coef0", o.coef0);
    num("C", o.C);
    num("epsilon", o.epsilon);
    num("tol", o.tol);
    integer("degree", o.degree);
    integer("landmarks", o.landmarks);
    integer("neighbors", o.neighbors);
    if (j.contains("select")) {
      const std::string s = j.at("select").get<std::string>();
      if (s != "loo" && s != "none") {
        throw UsageError("method " + m.name + ": options.select '" + s + "' (expected loo)");
      }
      select_loo = s == "loo";
    }
  } catch (const json::exception& e) {
    throw UsageError("method " + m.name + ": bad options: " + e.what());
  }
  retarget::check_method_options(o);
  return o;
}

rig::LoadOptions rig_options(const JobSpec& job) {
  rig::LoadOptions o;
  o.data_root = data_root_or_default(job.data_root);  // as every other command
  return o;
}

// Parameters of `rig` for every frame of a track: bound by canonical channel name; parameters no
// channel drives stay at their defaults. Returns #frames x #P.
Eigen::MatrixXd bind_track(const retarget::Sequence& track, const rig::Rig& rig,
                           const std::string& what, const RunOptions& options) {
  const auto binding = retarget::bind_channels(track.channels, rig.parameter_names());
  if (binding.num_bound() == 0) {
    throw UsageError(what + ": none of its channels names a parameter of the rig '" + rig.source +
                     "' (channels " + track.channels.front() + ", ...; parameters " +
                     (rig.parameter_names().empty() ? "none" : rig.parameter_names().front()) +
                     ", ...)");
  }
  if (options.global.verbose && !binding.unmatched_source.empty()) {
    std::string list;
    for (const auto& n : binding.unmatched_source) list += " " + n;
    say(options, what + ": channels that drive nothing on " + rig.source + ":" + list);
  }
  const Eigen::VectorXd defaults = rig.default_parameters();
  Eigen::MatrixXd P(track.num_frames(), defaults.size());
  for (int i = 0; i < track.num_frames(); ++i) {
    P.row(i) = defaults.transpose();
    for (size_t t = 0; t < binding.source_of_target.size(); ++t) {
      const int s = binding.source_of_target[t];
      if (s >= 0) P(i, static_cast<Eigen::Index>(t)) = track.values(i, s);
    }
  }
  return P;
}

// What a fit stage leaves for the render stage and for `rigmap encode`.
struct ClipInfo {
  double fps = 30.0;
  std::vector<int64_t> frames;
  std::string frames_dir;
  std::string pattern = kFramePattern;
};

void write_clip_info(const ClipInfo& clip, const std::string& path) {
  json j = {{"format", "rigmap-clip"},
            {"version", 1},
            {"fps", clip.fps},
            {"frames", clip.frames},
            {"frames_dir", clip.frames_dir},
            {"pattern", clip.pattern}};
  rigmap::AtomicFile f(path);
  f.stream() << j.dump() << '\n';
  f.commit();
}

ClipInfo read_clip_info(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    throw UsageError(path + ": missing (run the fit stage first: rigmap run JOB.json --stage fit)");
  }
  try {
    const json j = json::parse(in);
    ClipInfo c;
    c.fps = j.at("fps").get<double>();
    c.frames = j.at("frames").get<std::vector<int64_t>>();
    c.frames_dir = j.at("frames_dir").get<std::string>();
    c.pattern = j.at("pattern").get<std::string>();
    return c;
  } catch (const json::exception& e) {
    throw UsageError(path + ": not a rigmap clip description: " + e.what());
  }
}

// The frames the job's clip covers (render.frames; all when empty).
FrameSelection job_selection(const JobSpec& job) {
  FrameSelection s;
  if (!job.frames.empty()) parse_frame_range(job.frames, s);
  return s;
}

struct Examples {
  std::vector<int> rows;   // rows of the source
  Eigen::MatrixXd values;  // l x n
  std::vector<std::string> channels;
};

Examples load_examples(const JobSpec& job, const retarget::Sequence& src, const RunOptions& options,
                       Manifest& manifest) {
  Examples ex;
  retarget::Sequence labels;
  if (job.suggest_examples > 0) {
    ex.rows = retarget::suggest_frames(src.values, job.suggest_examples, src.valid);
    std::sort(ex.rows.begin(), ex.rows.end());  // the artist's poses come in frame order
    labels = rig::builtin_artist_pose(src, ex.rows);
    const std::string path = (fs::path(options.out_dir) / "examples.csv").string();
    retarget::write_sequence(labels, path);
    manifest.add_output(path, options.out_dir);
    std::string list;
    for (int r : ex.rows) list += " " + std::to_string(src.frames[r]);
    say(options, "suggest: posed frames" + list + " (" + job.artist + ")");
  } else {
    const std::string path = resolve(job, job.examples);
    labels = rig::load_sequence(path);
    retarget::check_solver_range(labels, path);
    manifest.add_input("examples", path);
    ex.rows = retarget::labelled_rows(src, labels, path, resolve(job, job.source));
  }
  ex.values = labels.values;
  ex.channels = labels.channels;
  return ex;
}

void fit_stage(const JobSpec& job, const RunOptions& options, const retarget::Sequence& src,
               Manifest& manifest) {
  const auto t0 = std::chrono::steady_clock::now();
  const Examples ex = load_examples(job, src, options, manifest);
  const auto slugs = method_slugs(job);
  fs::create_directories(fs::path(options.out_dir) / job.models_dir);
  fs::create_directories(fs::path(options.out_dir) / job.tracks_dir);
  json fitted = json::array();
  for (size_t i = 0; i < job.methods.size(); ++i) {
    const auto tm = std::chrono::steady_clock::now();
    bool loo = false;
    const retarget::MethodOptions mo = method_options(job.methods[i], loo);
    retarget::Model model;
    retarget::ModelFileNotes notes;
    notes.caption = job.methods[i].caption;
    if (loo) {
      retarget::Selection sel = retarget::select_loo(src.values, ex.rows, ex.values, mo, src.valid);
      model = std::move(sel.model);
      notes.selection = retarget::SelectionRecord{sel.loo_mse, sel.candidates, sel.options};
    } else {
      model = retarget::fit(src.values, ex.rows, ex.values, mo, src.valid);
    }
    model.input_channels = src.channels;
    model.output_channels = ex.channels;
    Eigen::MatrixXd F = model.apply(src.values);
    retarget::fill_invalid_rows(F, src.valid);

    retarget::Sequence track;
    track.channels = ex.channels;
    track.values = F;
    track.fps = src.fps;
    track.frames = src.frames;
    track.timecodes = src.timecodes;
    track.valid.assign(src.num_frames(), 1);  // invalid frames hold the nearest valid result
    track.format = "csv";
    const fs::path base = fs::path(options.out_dir);
    const std::string model_path = (base / job.models_dir / (slugs[i] + ".json")).string();
    const std::string csv_path = (base / job.tracks_dir / (slugs[i] + ".csv")).string();
    const std::string anim_path = (base / job.tracks_dir / (slugs[i] + ".anim")).string();
    retarget::save_model(model, model_path, notes);
    retarget::write_sequence(track, csv_path);
    retarget::WriteOptions anim;
    anim.node = "rig";
    retarget::write_sequence(track, anim_path, anim);
    for (const auto& p : {model_path, csv_path, anim_path}) manifest.add_output(p, options.out_dir);
    char line[256];
    std::snprintf(line, sizeof line, "fit: %-20s %6.2f s%s", slugs[i].c_str(), seconds_since(tm),
                  model.svr_converged ? "" : "  (SMO stopped before --tol)");
    say(options, line);
    fitted.push_back({{"method", job.methods[i].name}, {"model", model_path}, {"track", csv_path}});
  }
  ClipInfo clip;
  clip.fps = src.fps;
  for (int r : select_rows(src.frames, job_selection(job))) clip.frames.push_back(src.frames[r]);
  clip.frames_dir = job.frames_dir.empty() ? "frames" : job.frames_dir;
  write_clip_info(clip, (fs::path(options.out_dir) / "clip.json").string());
  manifest.set(
      "fit", {{"seconds", seconds_since(t0)}, {"methods", fitted}, {"labelled_frames", [&] {
                                                                      std::vector<int64_t> f;
                                                                      for (int r : ex.rows)
                                                                        f.push_back(src.frames[r]);
                                                                      return f;
                                                                    }()}});
}

struct Panel {
  const rig::Rig* rig = nullptr;
  render::Renderer* renderer = nullptr;  // one per rig, so each keeps its topology uploaded
  std::unique_ptr<rig::Evaluator> evaluator;
  render::Camera camera;
  Eigen::MatrixXd params;  // frames x #P
  render::Image image;
};

void render_stage(const JobSpec& job, const RunOptions& options, const retarget::Sequence& src,
                  Manifest& manifest) {
  const auto t0 = std::chrono::steady_clock::now();
  const fs::path base(options.out_dir);
  const ClipInfo clip = read_clip_info((base / "clip.json").string());
  std::vector<int64_t> expected;
  for (int r : select_rows(src.frames, job_selection(job))) expected.push_back(src.frames[r]);
  if (clip.frames != expected) {
    throw UsageError((base / "clip.json").string() +
                     ": its frames are not this job's (the fit stage ran on another source or "
                     "range; rerun it)");
  }
  // Rigs and tracks: the source panel, then one panel per method (models applied here, so that
  // shards only apply what the fit stage saved).
  const rig::LoadOptions lo = rig_options(job);
  const rig::Rig character = rig::load_rig(resolve(job, job.character), lo);
  std::unique_ptr<rig::Rig> actor;
  std::unique_ptr<render::VideoReader> video;
  if (!job.source_video.empty()) {
    video = std::make_unique<render::VideoReader>(resolve(job, job.source_video));
  } else if (!job.source_rig.empty()) {
    actor = std::make_unique<rig::Rig>(rig::load_rig(resolve(job, job.source_rig), lo));
  }
  render::GlContext gl(render::parse_gl_backend(job.gl));
  render::RendererOptions ro;
  ro.width = job.width;
  ro.height = job.height;
  // One renderer per rig: topology is uploaded once, each frame uploads positions and normals.
  render::Renderer character_renderer(gl, ro);
  std::unique_ptr<render::Renderer> actor_renderer;
  if (actor) actor_renderer = std::make_unique<render::Renderer>(gl, ro);
  const float aspect = character_renderer.aspect();
  render::CameraOptions co;
  co.view = render::parse_view_preset(job.view);

  std::vector<Panel> panels;
  std::vector<std::string> captions;
  const bool source_panel = actor || video;
  if (source_panel) {
    captions.push_back(video ? "source video" : "source: " + actor->name);
    Panel p;
    if (actor) {
      p.rig = actor.get();
      p.renderer = actor_renderer.get();
      p.evaluator = std::make_unique<rig::Evaluator>(*actor);
      p.camera = render::frame_camera(actor->neutral(), aspect, co);
      p.params = bind_track(src, *actor, "source " + job.source, options);
    }
    panels.push_back(std::move(p));
  }
  const auto slugs = method_slugs(job);
  render::CurveSet curves;
  for (size_t i = 0; i < job.methods.size(); ++i) {
    const std::string model_path = (base / job.models_dir / (slugs[i] + ".json")).string();
    const retarget::Model model = retarget::load_model(model_path);
    if (model.input_dim() != src.num_channels()) {
      throw UsageError(model_path + ": fitted on " + std::to_string(model.input_dim()) +
                       " source channels, the source has " + std::to_string(src.num_channels()));
    }
    retarget::Sequence track;
    track.channels = model.output_channels;
    track.values = model.apply(src.values);
    retarget::fill_invalid_rows(track.values, src.valid);
    Panel p;
    p.rig = &character;
    p.renderer = &character_renderer;
    p.evaluator = std::make_unique<rig::Evaluator>(character);
    p.camera = render::frame_camera(character.neutral(), aspect, co);
    p.params = bind_track(track, character, "method " + slugs[i], options);
    for (const auto& name : job.plot) {
      const int c = track.channel_index(name);
      if (c < 0) {
        throw UsageError("render.plot: '" + name + "' is not a parameter of method " + slugs[i]);
      }
      curves.names.push_back(name + " (" + job.methods[i].caption + ")");
      std::vector<float> v(track.values.rows());
      for (Eigen::Index r = 0; r < track.values.rows(); ++r) v[r] = float(track.values(r, c));
      curves.values.push_back(std::move(v));
    }
    captions.push_back(job.methods[i].caption);
    panels.push_back(std::move(p));
  }
  render::CompositorOptions copt;
  copt.panel_width = job.width;
  copt.panel_height = job.height;
  copt.captions = captions;
  copt.columns = panels.size() > 5 ? static_cast<int>(std::ceil(panels.size() / 2.0)) : 0;
  const render::Compositor compositor(copt, curves.names.empty() ? nullptr : &curves);

  // Which frames this run renders (the job's range, narrowed by --frames, --every, --shard); a
  // video and a contact sheet only from a run over the whole clip.
  const FrameSelection whole;
  const bool whole_clip = options.selection.first == whole.first &&
                          options.selection.last == whole.last && options.selection.every == 1 &&
                          options.selection.shards == 1;
  FrameSelection selection = options.selection;
  const FrameSelection clip_range = job_selection(job);
  selection.first = std::max(selection.first, clip_range.first);
  selection.last = std::min(selection.last, clip_range.last);
  const std::vector<int> rows = select_rows(src.frames, selection);
  const std::string frames_dir = (base / clip.frames_dir).string();
  fs::create_directories(frames_dir);
  render::ImageSequenceOptions so;
  so.directory = frames_dir;
  so.pattern = clip.pattern;
  so.write.png_compression = job.png_compression;
  std::unique_ptr<render::FrameSink> frame_sink =
      render::make_threaded_sink(render::make_image_sequence_sink(so));
  std::unique_ptr<render::FrameSink> video_sink;
  const std::string video_path = job.video.empty() ? "" : (base / job.video).string();
  if (!video_path.empty() && whole_clip) {
    render::VideoOptions vo;
    vo.path = video_path;
    vo.fps = render::fps_to_rational(src.fps);
    vo.crf = job.crf;
    vo.preset = job.preset;
    video_sink = render::make_threaded_sink(
        render::make_video_sink(compositor.width(), compositor.height(), vo));
  }
  // Contact sheet: frames evenly spread over the clip.
  std::vector<int> sheet_rows;
  if (!job.sheet.empty() && whole_clip && !rows.empty()) {
    const int n = std::min<int>(job.sheet_frames, static_cast<int>(rows.size()));
    for (int k = 0; k < n; ++k) {
      sheet_rows.push_back(rows[static_cast<size_t>(
          n == 1 ? 0 : std::lround(double(k) * (rows.size() - 1) / (n - 1)))]);
    }
  }
  std::vector<render::Image> sheet_tiles;
  std::vector<std::string> sheet_captions;

  Progress progress("render", static_cast<int64_t>(rows.size()), options.global.quiet);
  render::Image frame, source_image;
  std::vector<const render::Image*> panel_ptrs(panels.size());
  int64_t rendered = 0, skipped = 0;
  double t_eval = 0, t_draw = 0, t_compose = 0;
  for (size_t k = 0; k < rows.size(); ++k) {
    const int row = rows[k];
    const int64_t number = src.frames[row];
    const std::string file =
        (fs::path(frames_dir) / render::format_frame_name(clip.pattern, number)).string();
    if (!options.force && fs::exists(file)) {
      ++skipped;
      if (video_sink || std::count(sheet_rows.begin(), sheet_rows.end(), row)) {
        frame = render::read_image(file);
      }
    } else {
      for (size_t p = 0; p < panels.size(); ++p) {
        Panel& panel = panels[p];
        if (!panel.evaluator) {  // the source video
          if (!video->read_frame(row, panel.image)) panel.image = render::Image();
          panel_ptrs[p] = panel.image.empty() ? nullptr : &panel.image;
          continue;
        }
        auto te = std::chrono::steady_clock::now();
        const rig::Mesh& mesh = panel.evaluator->evaluate(panel.params.row(row).transpose());
        t_eval += seconds_since(te);
        auto td = std::chrono::steady_clock::now();
        panel.renderer->draw(mesh, panel.camera, render::Look{});
        panel.renderer->read(panel.image);
        t_draw += seconds_since(td);
        panel_ptrs[p] = &panel.image;
      }
      auto tc = std::chrono::steady_clock::now();
      render::FrameLabel label;
      label.frame = number;
      label.seconds = src.timecodes.empty() ? number / src.fps : src.timecodes[row];
      label.fps = src.fps;
      compositor.compose(panel_ptrs, label, row, frame);
      t_compose += seconds_since(tc);
      if (!job.frames_dir.empty() || !whole_clip) frame_sink->write(frame, number);
      ++rendered;
    }
    if (video_sink) video_sink->write(frame, number);
    if (std::count(sheet_rows.begin(), sheet_rows.end(), row)) {
      sheet_tiles.push_back(frame);
      sheet_captions.push_back("frame " + std::to_string(number));
    }
    progress.update(static_cast<int64_t>(k + 1));
  }
  frame_sink->finish();
  if (video_sink) {
    video_sink->finish();
    manifest.add_output(video_path, options.out_dir);
  }
  progress.finish();
  if (!sheet_tiles.empty()) {
    render::ContactSheetOptions cs;
    cs.columns = std::min<int>(4, static_cast<int>(sheet_tiles.size()));
    cs.title = "rigmap: " + job.source;
    const std::string sheet_path = (base / job.sheet).string();
    render::write_image(render::make_contact_sheet(sheet_tiles, sheet_captions, cs), sheet_path);
    manifest.add_output(sheet_path, options.out_dir);
  }
  manifest.set("renderer", gl.renderer_string());
  manifest.set("render", {{"seconds", seconds_since(t0)},
                          {"frames_rendered", rendered},
                          {"frames_skipped", skipped},
                          {"frames_dir", clip.frames_dir},
                          {"evaluate_seconds", t_eval},
                          {"draw_seconds", t_draw},
                          {"compose_seconds", t_compose}});
  if (options.global.verbose) say(options, "renderer: " + gl.renderer_string());
  if (skipped > 0) {
    say(options, "render: " + std::to_string(skipped) +
                     " frames were already complete and were kept (--force redoes them)");
  }
  if (!video_path.empty() && !whole_clip) {
    say(options, "render: a partial run writes no video; join the shards with: rigmap encode " +
                     options.out_dir + " -o " + video_path);
  }
}

}  // namespace

retarget::Sequence load_source(const JobSpec& job) {
  const std::string path = resolve(job, job.source);
  retarget::Sequence s = rig::load_sequence(path);
  retarget::check_solver_range(s, path);
  return s;
}

void run_job(const JobSpec& job, const RunOptions& options) {
  if (options.stage != "fit" && options.stage != "render" && options.stage != "all") {
    throw UsageError("--stage '" + options.stage + "' (expected fit, render or all)");
  }
  check_job(job);
  fs::create_directories(options.out_dir);
  const auto t0 = std::chrono::steady_clock::now();
  Manifest manifest("run");
  manifest.set("job", job.to_json());
  manifest.set("stage", options.stage);
  if (!job.path.empty()) manifest.add_input("job", job.path);
  manifest.add_input("source", resolve(job, job.source));
  manifest.add_input("character", resolve(job, job.character));
  if (!job.source_rig.empty()) manifest.add_input("source_rig", resolve(job, job.source_rig));
  if (!job.source_video.empty()) manifest.add_input("source_video", resolve(job, job.source_video));

  const retarget::Sequence src = load_source(job);
  say(
      options, "source: " + job.source + ": " + std::to_string(src.num_frames()) + " frames (" +
                   std::to_string(src.num_valid()) + " valid), " +
                   std::to_string(src.num_channels()) + " channels, " +
                   [&] {
                     char b[32];
                     std::snprintf(b, sizeof b, "%.3g", src.fps);
                     return std::string(b);
                   }() +
                   " fps");
  if (options.stage != "render") fit_stage(job, options, src, manifest);
  if (options.stage != "fit") render_stage(job, options, src, manifest);

  std::string name = "manifest";
  if (options.stage != "all") name += "-" + options.stage;
  if (options.selection.shards > 1) name += "-shard" + std::to_string(options.selection.shard);
  const std::string manifest_path = (fs::path(options.out_dir) / (name + ".json")).string();
  manifest.set("seconds", seconds_since(t0));
  manifest.write(manifest_path);
  say(options, "wrote " + options.out_dir + " (" + manifest_path + ") in " +
                   format_duration(seconds_since(t0)));
}

void encode_clip(const std::string& dir, const std::string& out_path,
                 const EncodeOptions& options) {
  const ClipInfo clip = read_clip_info((fs::path(dir) / "clip.json").string());
  const fs::path frames_dir = fs::path(dir) / clip.frames_dir;
  std::vector<int64_t> missing;
  for (int64_t f : clip.frames) {
    if (!fs::exists(frames_dir / render::format_frame_name(clip.pattern, f))) missing.push_back(f);
  }
  if (!missing.empty()) {
    // Runs of consecutive frames read better than thousands of numbers.
    std::string list;
    for (size_t i = 0; i < missing.size();) {
      size_t j = i;
      while (j + 1 < missing.size() && missing[j + 1] == missing[j] + 1) ++j;
      list += (list.empty() ? "" : ", ") + std::to_string(missing[i]) +
              (j > i ? "-" + std::to_string(missing[j]) : "");
      i = j + 1;
    }
    throw UsageError(frames_dir.string() + ": " + std::to_string(missing.size()) + " of " +
                     std::to_string(clip.frames.size()) + " frames are missing: " + list);
  }
  if (clip.frames.empty()) throw UsageError(dir + ": the clip has no frames");
  render::Image image = render::read_image(
      (frames_dir / render::format_frame_name(clip.pattern, clip.frames[0])).string());
  render::VideoOptions vo;
  vo.path = out_path;
  vo.fps = render::fps_to_rational(clip.fps);
  vo.crf = options.crf;
  vo.preset = options.preset;
  auto sink = render::make_threaded_sink(render::make_video_sink(image.width, image.height, vo));
  Progress progress("encode", static_cast<int64_t>(clip.frames.size()), options.quiet);
  for (size_t i = 0; i < clip.frames.size(); ++i) {
    if (i > 0) {
      image = render::read_image(
          (frames_dir / render::format_frame_name(clip.pattern, clip.frames[i])).string());
    }
    sink->write(image, clip.frames[i]);
    progress.update(static_cast<int64_t>(i + 1));
  }
  sink->finish();
  progress.finish();
}

}  // namespace cli
