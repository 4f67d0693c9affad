// rigmap.Comparison: a comparison clip as `rigmap compare` builds and renders it (the one builder,
// pipeline/comparison.h; the outputs through pipeline/render_options.h): render(frame) to an
// array, write() to files.
#include <memory>
#include <mutex>
#include <utility>

#include "bindings.h"
#include "pipeline/comparison.h"
#include "pipeline/frame_selection.h"
#include "pipeline/render_options.h"
#include "render/clip.h"
#include "render/clip_outputs.h"
#include "render/clip_source.h"

namespace rigmap_python {

namespace {

std::string path_text(const py::object& value) {
  return py::module_::import("os").attr("fspath")(value).cast<std::string>();
}

// A rig posed by a track; `as_source`: a path is read as a source performance (the scale rule,
// as `rigmap compare --source` reads it), else as a rig track (as written, as --panel's).
pipeline::PosedTrack posed(const std::string& caption, const py::object& rig,
                           const py::object& track, const std::string& data_root,
                           bool as_source = false) {
  const std::shared_ptr<PySequence> sequence =
      as_source ? source_argument(track) : sequence_argument(track);
  return {caption, rig.is_none() ? nullptr : rig_argument(rig, data_root), sequence->sequence,
          sequence->name};
}

// The kwargs into the comparison's spec, as `rigmap compare`'s flags fill it (the names in
// messages are the kwargs').
pipeline::ComparisonSpec comparison_spec(const std::vector<py::tuple>& panels,
                                         const py::object& source, const py::object& source_rig,
                                         const py::object& truth, const py::object& truth_rig,
                                         double error_max, const py::object& examples,
                                         const std::vector<std::string>& plot,
                                         const py::object& frames, int every,
                                         const std::string& data_root) {
  pipeline::ComparisonSpec spec;
  spec.names = {"panel", "source", "examples", "error_max", "plot", "frames"};
  if (panels.empty()) throw py::value_error("give at least one panel (caption, rig, track)");
  for (const py::tuple& p : panels) {
    if (p.size() != 3) throw py::value_error("a panel is (caption, rig, track)");
    spec.panels.push_back(posed(p[0].cast<std::string>(), p[1], p[2], data_root));
  }
  if (!source.is_none()) {
    const bool is_path = !py::isinstance<PySequence>(source);
    const std::string path = is_path ? path_text(source) : "";
    const render::SourceKind kind = is_path ? render::source_kind(path) : render::SourceKind::track;
    if (kind == render::SourceKind::video) {
      spec.source = pipeline::ComparisonSpec::Source::video;
      spec.source_media = path;
    } else if (kind == render::SourceKind::images) {
      spec.source = pipeline::ComparisonSpec::Source::images;
      spec.source_media = render::image_source_pattern(path);
    } else {
      spec.source = pipeline::ComparisonSpec::Source::performance;
      spec.source_performance = posed("", source_rig, source, data_root, true);
    }
    spec.subject.source = is_path ? path : spec.source_performance.name;
  }
  if (!truth.is_none()) spec.truth = posed("truth", truth_rig, truth, data_root);
  spec.error_max_mm = error_max;
  if (!examples.is_none()) {
    const std::shared_ptr<PySequence> labelled = examples_argument(examples);
    spec.examples = labelled->sequence;
    spec.examples_name = labelled->name;
  }
  spec.plot = plot;
  if (!frames.is_none()) {
    if (py::isinstance<py::str>(frames)) {
      pipeline::parse_frame_range(frames.cast<std::string>(), spec.selection);
    } else {
      const auto range = frames.cast<std::pair<int64_t, int64_t>>();
      spec.selection.first = range.first;
      spec.selection.last = range.second;
    }
  }
  if (every < 1) throw py::value_error("every must be >= 1");
  spec.selection.every = every;
  return spec;
}

// A comparison clip as `rigmap compare` builds it: the source panel, one panel per method, the
// truth and error views, the guess marks, the captions, frame label and curve strip, the
// burn-ins, over the first track's frames (a range, every Nth).
class Comparison {
 public:
  Comparison(const std::vector<py::tuple>& panels, const py::object& source,
             const py::object& source_rig, const py::object& truth, const py::object& truth_rig,
             double error_max, const py::object& examples, const py::object& size,
             const std::string& view, bool ortho, bool wireframe,
             const std::vector<std::string>& plot, const py::object& frames, int every, bool slate,
             bool burnins, const std::string& shot, const std::string& gl, const Path& data_root,
             const std::string& look) {
    pipeline::ComparisonSpec spec =
        comparison_spec(panels, source, source_rig, truth, truth_rig, error_max, examples, plot,
                        frames, every, data_root);
    spec.look = look_of(size, view, ortho, wireframe, look);
    spec.review.slate = slate;
    spec.review.burnins = burnins;
    spec.review.shot = shot;
    const render::GlBackend backend = pipeline::gl_backend(gl);
    every_ = every;
    slate_ = slate;
    py::gil_scoped_release release;
    pipeline::Comparison built = pipeline::build_comparison(spec);
    rows_ = built.rows;
    source_video_ = built.source_video;
    rigs_ = built.rigs;
    gl_ = std::make_unique<render::GlContext>(backend);
    clip_ = std::make_unique<render::ClipRenderer>(*gl_, std::move(built.panels),
                                                   std::move(built.timeline), built.options);
  }

  std::vector<int64_t> frames() const {
    std::vector<int64_t> numbers;
    for (int row : rows_) numbers.push_back(clip_->timeline().frames[static_cast<size_t>(row)]);
    return numbers;
  }

  py::array_t<uint8_t> render_frame(int64_t frame) {
    const auto& numbers = clip_->timeline().frames;
    size_t k = 0;
    while (k < rows_.size() && numbers[static_cast<size_t>(rows_[k])] != frame) ++k;
    if (k == rows_.size()) {
      throw rigmap::InputError("frame", 0, 0,
                               std::to_string(frame) + " is not a frame of this comparison");
    }
    py::gil_scoped_release release;
    std::lock_guard<std::mutex> lock(mutex_);
    const render::Image& image = clip_->render_frame(rows_[k], static_cast<int>(k));
    py::gil_scoped_acquire acquire;
    return rgb_array(image.width, image.height, image.pixels.data());
  }

  // Every frame into frame_%05d.png files and / or a video (headed by the slate with slate=True,
  // the source video's sound in it), as `rigmap compare -o DIR --video`.
  void write(const Path& out_dir, const Path& video, bool no_frames, int png_compression, int crf,
             const std::string& preset, const std::function<void(int64_t, int64_t)>& progress,
             const std::string& codec) {
    const std::string codec_problem = render::video_codec_problem(codec, video);
    if (!codec_problem.empty()) throw py::value_error("codec: " + codec_problem);
    pipeline::OutputOptions output;
    output.out_dir = out_dir;
    output.video = video;
    output.no_frames = no_frames;
    output.png_compression = png_compression;
    output.crf = crf;
    output.preset = preset;
    output.codec = codec;
    py::gil_scoped_release release;
    std::lock_guard<std::mutex> lock(mutex_);
    const render::ClipOutputOptions files =
        pipeline::clip_files(output, clip_->timeline(), rows_, every_, source_video_);
    std::function<void(int64_t, int64_t)> report;
    if (progress) {
      report = [&progress](int64_t done, int64_t total) {
        py::gil_scoped_acquire acquire;
        progress(done, total);
      };
    }
    pipeline::write_clip(*clip_, rows_, files, slate_, report);
  }

  int width() const { return clip_->width(); }
  int height() const { return clip_->height(); }

 private:
  std::vector<std::shared_ptr<const rig::Rig>> rigs_;  // what the panels show
  std::vector<int> rows_;
  int every_ = 1;
  bool slate_ = false;
  std::string source_video_;
  std::mutex mutex_;
  std::unique_ptr<render::GlContext> gl_;
  std::unique_ptr<render::ClipRenderer> clip_;
};

}  // namespace

void bind_comparison(py::module_& m) {
  py::class_<Comparison>(m, "Comparison", R"(A comparison clip, as `rigmap compare` renders it.

panels: [(caption, rig, track), ...], each track bound to its rig by channel name; the clip's
frames are the first track's (frames="A-B" or (A, B) keeps a range, every=N every Nth).
source: a performance (shown on source_rig, default builtin:ict-actor), a folder or pattern of
numbered images, or a video. truth: the true track (on truth_rig, default the first panel's
rig): a truth panel beside the methods and each method's error view under it, on the scale
error_max (mm; 0: automatic). examples: the labelled frames (an examples file or Sequence),
which mark the frames where the methods extrapolate (measured over a source performance).
plot: channels of the first track drawn in the strip under the panels. slate, burnins, shot:
the review options of `--slate --burnins --shot` (shot default "rigmap"). look: flat or studio,
as --look. render(frame) ->
H x W x 3 uint8; write(out_dir, video=...) renders every frame to files, as
`rigmap compare -o DIR --video clip.mp4`. Releases the GIL while drawing.)")
      .def(py::init<const std::vector<py::tuple>&, const py::object&, const py::object&,
                    const py::object&, const py::object&, double, const py::object&,
                    const py::object&, const std::string&, bool, bool,
                    const std::vector<std::string>&, const py::object&, int, bool, bool,
                    const std::string&, const std::string&, const Path&, const std::string&>(),
           py::arg("panels"), py::kw_only(), py::arg("source") = py::none(),
           py::arg("source_rig") = "builtin:ict-actor", py::arg("truth") = py::none(),
           py::arg("truth_rig") = py::none(), py::arg("error_max") = 0.0,
           py::arg("examples") = py::none(), py::arg("size") = 512, py::arg("view") = "front",
           py::arg("ortho") = false, py::arg("wireframe") = false,
           py::arg("plot") = std::vector<std::string>{}, py::arg("frames") = py::none(),
           py::arg("every") = 1, py::arg("slate") = false, py::arg("burnins") = false,
           py::arg("shot") = "", py::arg("gl") = "osmesa", py::arg("data_root") = "",
           py::arg("look") = render::look_style_name(render::kDefaultLookStyle))
      .def_property_readonly("frames", &Comparison::frames, "The frame numbers of the clip.")
      .def_property_readonly("width", &Comparison::width)
      .def_property_readonly("height", &Comparison::height)
      .def("render", &Comparison::render_frame, py::arg("frame"),
           "One composed frame (a frame number of `frames`) as H x W x 3 uint8.")
      .def("write", &Comparison::write, py::arg("out_dir"), py::arg("video") = "",
           py::arg("no_frames") = false, py::arg("png_compression") = 1, py::arg("crf") = 18,
           py::arg("preset") = "veryfast", py::arg("progress") = nullptr, py::arg("codec") = "h264",
           "Every frame to out_dir/frame_%05d.png and / or a video (.mp4, or .mov with PCM sound; "
           "codec h264 or prores, which needs .mov; at the track's rate / every, headed by the "
           "slate with slate=True); progress(done, total).");
}

}  // namespace rigmap_python
