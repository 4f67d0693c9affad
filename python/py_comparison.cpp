// rigmap.Comparison: a comparison clip as `rigmap compare` builds and renders it (render/clip.h,
// the options through pipeline/render_options.h): render(frame) to an array, write() to files.
#include <memory>
#include <mutex>
#include <utility>

#include "bindings.h"
#include "pipeline/frame_selection.h"
#include "pipeline/render_options.h"
#include "render/clip.h"
#include "render/clip_outputs.h"
#include "render/clip_source.h"
#include "render/review.h"
#include "render/timeline.h"
#include "rig/bind.h"

namespace rigmap_python {

namespace {

// A comparison clip as `rigmap compare` builds it: the source panel, one panel per method, the
// captions, frame label and curve strip, over the first track's frames (a range, every Nth).
class Comparison {
 public:
  Comparison(const std::vector<py::tuple>& panels, const py::object& source,
             const py::object& source_rig, const py::object& size, const std::string& view,
             bool ortho, bool wireframe, const std::vector<std::string>& plot,
             const py::object& frames, int every, const std::string& gl, const Path& data_root) {
    if (panels.empty()) throw py::value_error("give at least one panel (caption, rig, track)");
    render::ClipOptions options = clip_options_of(size, view, ortho, wireframe, gl);
    const render::GlBackend backend = pipeline::gl_backend(gl);
    for (const py::tuple& p : panels) {
      if (p.size() != 3) throw py::value_error("a panel is (caption, rig, track)");
      captions_.push_back(p[0].cast<std::string>());
      rigs_.push_back(rig_argument(p[1], data_root));
      tracks_.push_back(sequence_argument(p[2]));
    }
    const retarget::Sequence& clip_track = tracks_.front()->sequence;
    for (size_t i = 1; i < tracks_.size(); ++i) {
      if (tracks_[i]->sequence.frames != clip_track.frames) {
        throw rigmap::InputError(tracks_[i]->name, "",
                                 "has other frames than " + tracks_.front()->name);
      }
    }
    pipeline::FrameSelection selection;
    if (!frames.is_none()) {
      const std::string text = py::isinstance<py::str>(frames) ? frames.cast<std::string>() : [&] {
        const auto ab = frames.cast<std::pair<int64_t, int64_t>>();
        return std::to_string(ab.first) + "-" + std::to_string(ab.second);
      }();
      pipeline::parse_frame_range(text, selection);
    }
    if (every < 1) throw py::value_error("every must be >= 1");
    selection.every = every;
    rows_ = pipeline::select_rows(clip_track.frames, selection);
    if (rows_.empty()) throw rigmap::InputError("frames", 0, 0, "selects no frame of the track");

    std::vector<render::ClipPanel> clip_panels;
    if (!source.is_none()) {
      render::ClipPanel panel;
      panel.caption = "source";
      const bool is_path = !py::isinstance<PySequence>(source);
      const std::string path =
          is_path ? py::module_::import("os").attr("fspath")(source).cast<std::string>() : "";
      const render::SourceKind kind =
          is_path ? render::source_kind(path) : render::SourceKind::track;
      if (kind == render::SourceKind::video) {
        panel.video = path;
        panel.caption = "source video";
      } else if (kind == render::SourceKind::images) {
        panel.image_pattern = render::image_source_pattern(path);
      } else {
        rigs_.push_back(rig_argument(source_rig, data_root));
        tracks_.push_back(sequence_argument(source));
        panel = source_panel(*rigs_.back(), *tracks_.back());
      }
      clip_panels.push_back(std::move(panel));
    }
    for (size_t i = 0; i < captions_.size(); ++i) {
      render::ClipPanel panel;
      panel.caption = captions_[i];
      panel.rig = rigs_[i].get();
      panel.parameters =
          rig::bind_track(tracks_[i]->sequence, *rigs_[i], tracks_[i]->name).parameters;
      panel.frames = tracks_[i]->sequence.frames;
      clip_panels.push_back(std::move(panel));
    }
    render::add_track_curves(clip_track, plot, rows_, "", "plot", tracks_.front()->name,
                             options.curves);
    options.curves_over_run = true;
    py::gil_scoped_release release;
    gl_ = std::make_unique<render::GlContext>(backend);
    clip_ = std::make_unique<render::ClipRenderer>(*gl_, std::move(clip_panels),
                                                   render::timeline_of(clip_track), options);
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

  // Every frame into frame_%05d.png files and / or a video, as `rigmap compare -o DIR --video`.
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
    const render::ClipOutputs outputs =
        render::make_clip_outputs(pipeline::clip_output_options(output, clip_->timeline().fps, 1),
                                  clip_->width(), clip_->height());
    render::ClipRun run;
    run.rows = rows_;
    outputs.attach(run);
    if (progress) {
      run.progress = [&progress](int64_t done, int64_t total) {
        py::gil_scoped_acquire acquire;
        progress(done, total);
      };
    }
    clip_->run(run);
  }

  int width() const { return clip_->width(); }
  int height() const { return clip_->height(); }

 private:
  static render::ClipPanel source_panel(const rig::Rig& r, const PySequence& track) {
    render::ClipPanel panel;
    panel.caption = "source: " + r.name;
    panel.rig = &r;
    panel.parameters = rig::bind_track(track.sequence, r, track.name).parameters;
    panel.frames = track.sequence.frames;
    return panel;
  }

  std::vector<std::string> captions_;
  std::vector<std::shared_ptr<const rig::Rig>> rigs_;
  std::vector<std::shared_ptr<PySequence>> tracks_;
  std::vector<int> rows_;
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
numbered images, or a video. plot: channels of the first track drawn in the strip under the
panels. render(frame) -> H x W x 3 uint8; write(out_dir, video=...) renders every frame to
files, as `rigmap compare -o DIR --video clip.mp4`. Releases the GIL while drawing.)")
      .def(py::init<const std::vector<py::tuple>&, const py::object&, const py::object&,
                    const py::object&, const std::string&, bool, bool,
                    const std::vector<std::string>&, const py::object&, int, const std::string&,
                    const Path&>(),
           py::arg("panels"), py::kw_only(), py::arg("source") = py::none(),
           py::arg("source_rig") = "builtin:ict-actor", py::arg("size") = 512,
           py::arg("view") = "front", py::arg("ortho") = false, py::arg("wireframe") = false,
           py::arg("plot") = std::vector<std::string>{}, py::arg("frames") = py::none(),
           py::arg("every") = 1, py::arg("gl") = "osmesa", py::arg("data_root") = "")
      .def_property_readonly("frames", &Comparison::frames, "The frame numbers of the clip.")
      .def_property_readonly("width", &Comparison::width)
      .def_property_readonly("height", &Comparison::height)
      .def("render", &Comparison::render_frame, py::arg("frame"),
           "One composed frame (a frame number of `frames`) as H x W x 3 uint8.")
      .def("write", &Comparison::write, py::arg("out_dir"), py::arg("video") = "",
           py::arg("no_frames") = false, py::arg("png_compression") = 1, py::arg("crf") = 18,
           py::arg("preset") = "veryfast", py::arg("progress") = nullptr, py::arg("codec") = "h264",
           "Every frame to out_dir/frame_%05d.png and / or a video (.mp4, or .mov with PCM sound; "
           "codec h264 or prores, which needs .mov); progress(done, total).");
}

}  // namespace rigmap_python
