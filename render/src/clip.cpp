#include "render/clip.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <utility>

#include "base/error.h"
#include "render/colormap.h"
#include "render/contact_sheet.h"
#include "render/image_io.h"
#include "render/occlusion.h"
#include "render/renderer.h"
#include "render/timeline.h"
#include "rig/evaluator.h"

namespace render {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// The largest distance between the same vertex of two meshes (mesh units); each distance, times
// `scale`, into `out` when given.
double vertex_distances(const rig::Mesh& a, const rig::Mesh& b, double scale,
                        std::vector<double>* out) {
  const auto& pa = a.trimesh.points();
  const auto& pb = b.trimesh.points();
  const size_t n = a.trimesh.n_vertices();
  if (out) out->resize(n);
  double largest = 0.0;
  for (size_t v = 0; v < n; ++v) {
    const double d = static_cast<double>((pa[v] - pb[v]).norm());
    largest = std::max(largest, d);
    if (out) (*out)[v] = d * scale;
  }
  return largest;
}

}  // namespace

struct ClipRenderer::Impl {
  struct Panel {
    ClipPanel spec;
    Renderer* renderer = nullptr;
    std::unique_ptr<rig::Evaluator> evaluator;
    Camera camera;
    std::vector<int> parameter_row;  // per timeline row, or -1 (blank)
    Eigen::VectorXd parameters;      // the row being drawn
    std::unique_ptr<VideoReader> video;
    Image image;
    const rig::Mesh* mesh = nullptr;  // what the evaluator gave for the row drawn (null: blank)
    std::vector<double> distances;    // an error view's, in mm
    std::vector<Color> colors;
  };

  ClipTimeline timeline;
  ClipOptions options;
  std::vector<std::pair<const rig::Rig*, std::unique_ptr<Renderer>>> renderers;  // one per rig
  std::vector<Panel> panels;
  std::vector<const Image*> panel_images;
  std::unique_ptr<Compositor> compositor;
  Image frame;
  double error_max_mm = 0.0;
  Look error_look;  // the clip's look on the error views' background
  double evaluate_seconds = 0, draw_seconds = 0, compose_seconds = 0;
  int occlusion_baked = 0, occlusion_reused = 0;
  double occlusion_seconds = 0;
  bool occlusion_cache_folder = false;

  Renderer& renderer_of(const GlContext& gl, const rig::Rig* rig) {
    for (auto& entry : renderers) {
      if (entry.first == rig) return *entry.second;
    }
    renderers.emplace_back(rig,
                           std::make_unique<Renderer>(
                               gl, RendererOptions{options.panel_width, options.panel_height, 4}));
    // The studio look darkens the light by the neutral's occlusion, baked once per rig.
    if (options.look.studio) {
      const auto start = Clock::now();
      const NeutralOcclusion occlusion = neutral_occlusion(*rig, options.occlusion_cache_dir);
      renderers.back().second->set_occlusion(occlusion.values);
      occlusion_seconds += seconds_since(start);
      (occlusion.from == NeutralOcclusion::From::baked ? occlusion_baked : occlusion_reused) += 1;
      occlusion_cache_folder = occlusion_cache_folder || !occlusion.cache_file.empty();
    }
    return *renderers.back().second;
  }

  void draw_panel(Panel& panel, int row) {
    const rig::Mesh* evaluated = evaluate(panel, row);
    panel.mesh = evaluated;
    if (!evaluated) {
      panel.image = Image();
      return;
    }
    const rig::Mesh& mesh = *evaluated;
    const auto draw_start = Clock::now();
    panel.renderer->draw(mesh, panel.camera, options.look);
    panel.renderer->read(panel.image);
    draw_seconds += seconds_since(draw_start);
  }

  // The mesh of a rig panel at timeline row `row`, or null where its track lacks the frame.
  const rig::Mesh* evaluate(Panel& panel, int row) {
    const int frame_number_row = panel.parameter_row[static_cast<size_t>(row)];
    if (frame_number_row < 0) return nullptr;
    panel.parameters = panel.spec.parameters.row(frame_number_row).transpose();
    const auto evaluate_start = Clock::now();
    const rig::Mesh& mesh = panel.evaluator->evaluate(panel.parameters);
    evaluate_seconds += seconds_since(evaluate_start);
    return &mesh;
  }

  // An error view: the meshes its panels drew for this row (they come before it).
  void draw_error(Panel& panel) {
    const Panel& of = panels[static_cast<size_t>(panel.spec.error_of)];
    const Panel& truth = panels[static_cast<size_t>(panel.spec.error_against)];
    if (!of.mesh || !truth.mesh) {
      panel.image = Image();
      return;
    }
    const auto draw_start = Clock::now();
    vertex_distances(*of.mesh, *truth.mesh, options.error.unit_mm, &panel.distances);
    panel.colors.resize(panel.distances.size());
    for (size_t v = 0; v < panel.distances.size(); ++v) {
      panel.colors[v] = error_color(panel.distances[v] / error_max_mm);
    }
    of.renderer->draw(*of.mesh, of.camera, error_look, &panel.colors);
    of.renderer->read(panel.image);
    // The legend: a bar along the bottom with 0, half and the top of the scale.
    const int w = panel.image.width, h = panel.image.height;
    const int margin = std::max(4, w / 32), bar = std::max(4, h / 40);
    const int font_size = std::clamp(w / 16, 9, 14);
    draw_error_legend(panel.image, margin, h - margin - font_size - 3 - bar, w - 2 * margin, bar,
                      error_max_mm, "mm", font_size, options.error.text);
    draw_seconds += seconds_since(draw_start);
  }

  // The largest vertex distance (mm) of any error view over the timeline (at most 240 rows).
  // The largest 99th percentile of an error view's vertex distances (mm) over the timeline (every
  // row, or 240 spread evenly over it).
  double error_extent_mm() {
    std::vector<int> all(timeline.frames.size());
    for (size_t r = 0; r < all.size(); ++r) all[r] = static_cast<int>(r);
    double largest = 0.0;
    std::vector<double> distances;
    for (int row : spread_rows(all, 240)) {
      for (Panel& panel : panels) panel.mesh = panel.evaluator ? evaluate(panel, row) : nullptr;
      for (const Panel& panel : panels) {
        if (panel.spec.error_of < 0) continue;
        const rig::Mesh* of = panels[static_cast<size_t>(panel.spec.error_of)].mesh;
        const rig::Mesh* truth = panels[static_cast<size_t>(panel.spec.error_against)].mesh;
        if (!of || !truth) continue;
        vertex_distances(*of, *truth, 1.0, &distances);
        if (distances.empty()) continue;
        const auto at = distances.begin() + static_cast<std::ptrdiff_t>(
                                                0.99 * static_cast<double>(distances.size() - 1));
        std::nth_element(distances.begin(), at, distances.end());
        largest = std::max(largest, *at);
      }
    }
    for (Panel& panel : panels) panel.mesh = nullptr;
    evaluate_seconds = 0;
    return largest * options.error.unit_mm;
  }

  void fill_panel(Panel& panel, int row) {
    if (panel.evaluator) {
      draw_panel(panel, row);
    } else if (panel.spec.error_of >= 0) {
      draw_error(panel);
    } else if (panel.video) {
      if (!panel.video->read_frame(row, panel.image)) panel.image = Image();
    } else if (!panel.spec.image_pattern.empty()) {
      const std::string file =
          format_frame_name(panel.spec.image_pattern, timeline.frames[static_cast<size_t>(row)]);
      panel.image = fs::exists(file) ? read_image(file) : Image();
    }
  }

  const Image& render(int row, int run_index) {
    for (size_t i = 0; i < panels.size(); ++i) fill_panel(panels[i], row);
    if (!compositor && options.burnins.empty()) return panels.front().image;
    const auto compose_start = Clock::now();
    FrameLabel label;
    label.frame = timeline.frames[static_cast<size_t>(row)];
    label.seconds = timeline.timecodes.empty() ? label.frame / timeline.fps
                                               : timeline.timecodes[static_cast<size_t>(row)];
    label.fps = timeline.fps;
    label.guessing =
        !options.extrapolation.empty() && options.extrapolation[static_cast<size_t>(row)] > 1.0;
    if (!compositor) {  // one panel with burn-ins
      frame = panels.front().image;
      if (frame.empty()) frame = Image(options.panel_width, options.panel_height);
      draw_burnins(frame, options.burnins, label);
      compose_seconds += seconds_since(compose_start);
      return frame;
    }
    compositor->compose(panel_images, label, options.curves_over_run ? run_index : row, frame);
    draw_burnins(frame, options.burnins, label);
    compose_seconds += seconds_since(compose_start);
    return frame;
  }
};

ClipRenderer::ClipRenderer(const GlContext& gl, std::vector<ClipPanel> panels,
                           ClipTimeline timeline, const ClipOptions& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& clip = *impl_;
  clip.timeline = std::move(timeline);
  clip.options = options;
  if (panels.empty()) throw std::invalid_argument("clip: no panels");
  if (!options.compose && (panels.size() != 1 || !panels.front().rig)) {
    throw std::invalid_argument("clip: a clip without composition has exactly one rig panel");
  }
  const size_t rows = clip.timeline.frames.size();
  const float aspect = static_cast<float>(options.panel_width) / options.panel_height;
  if (!options.extrapolation.empty() && options.extrapolation.size() != rows) {
    throw std::invalid_argument("clip: " + std::to_string(options.extrapolation.size()) +
                                " extrapolation flags for " + std::to_string(rows) + " rows");
  }
  std::vector<std::string> captions;
  std::vector<uint8_t> guess_marked;
  for (ClipPanel& spec : panels) {
    captions.push_back(spec.caption);
    guess_marked.push_back(spec.guesses ? 1 : 0);
    Impl::Panel panel;
    panel.spec = std::move(spec);
    if (const rig::Rig* rig = panel.spec.rig) {
      const Eigen::MatrixXd& parameters = panel.spec.parameters;
      if (parameters.cols() != static_cast<Eigen::Index>(rig->parameter_names().size())) {
        throw std::invalid_argument("clip: panel '" + panel.spec.caption + "' has " +
                                    std::to_string(parameters.cols()) + " parameters for " +
                                    std::to_string(rig->parameter_names().size()));
      }
      const std::vector<int64_t>& frames = panel.spec.frames;
      if (frames.empty() ? parameters.rows() < static_cast<Eigen::Index>(rows)
                         : parameters.rows() != static_cast<Eigen::Index>(frames.size())) {
        throw std::invalid_argument("clip: panel '" + panel.spec.caption + "' has " +
                                    std::to_string(parameters.rows()) + " parameter rows");
      }
      panel.parameter_row.resize(rows);
      for (size_t r = 0; r < rows; ++r) {
        if (frames.empty()) {
          panel.parameter_row[r] = static_cast<int>(r);
          continue;
        }
        const auto it = std::lower_bound(frames.begin(), frames.end(), clip.timeline.frames[r]);
        panel.parameter_row[r] = (it == frames.end() || *it != clip.timeline.frames[r])
                                     ? -1
                                     : static_cast<int>(it - frames.begin());
      }
      panel.renderer = &clip.renderer_of(gl, rig);
      panel.evaluator = std::make_unique<rig::Evaluator>(*rig);
      panel.camera = frame_camera(rig->neutral(), aspect, options.camera);
      panel.parameters.resize(parameters.cols());
    } else if (!panel.spec.video.empty()) {
      panel.video = std::make_unique<VideoReader>(panel.spec.video);
    } else if (panel.spec.error_of >= 0 || panel.spec.error_against >= 0) {
      const int self = static_cast<int>(clip.panels.size());
      const auto rig_before = [&](int index) -> const rig::Rig* {
        return index >= 0 && index < self ? clip.panels[static_cast<size_t>(index)].spec.rig
                                          : nullptr;
      };
      const rig::Rig* of = rig_before(panel.spec.error_of);
      const rig::Rig* truth = rig_before(panel.spec.error_against);
      if (!of || !truth) {
        throw std::invalid_argument("clip: error view '" + panel.spec.caption +
                                    "' needs two rig panels before it");
      }
      if (of->neutral().trimesh.n_vertices() != truth->neutral().trimesh.n_vertices()) {
        throw rigmap::InputError("", "error view '" + panel.spec.caption + "'",
                                 of->name + " has " +
                                     std::to_string(of->neutral().trimesh.n_vertices()) +
                                     " vertices, the truth " + truth->name + " " +
                                     std::to_string(truth->neutral().trimesh.n_vertices()) +
                                     ", expected the same vertices");
      }
    }
    clip.panels.push_back(std::move(panel));
  }
  const bool has_error_views =
      std::any_of(clip.panels.begin(), clip.panels.end(),
                  [](const Impl::Panel& p) { return p.spec.error_of >= 0; });
  if (has_error_views) {
    if (!(options.error.unit_mm > 0.0) || !(options.error.max_mm >= 0.0)) {
      throw rigmap::InputError("", "error scale",
                               "unit_mm and max_mm must be positive (max_mm 0: automatic)");
    }
    clip.error_look = options.look;
    clip.error_look.background = options.error.background;
    clip.error_max_mm =
        options.error.max_mm > 0.0 ? options.error.max_mm : nice_scale(clip.error_extent_mm());
  }
  clip.panel_images.resize(clip.panels.size());
  for (size_t i = 0; i < clip.panels.size(); ++i) clip.panel_images[i] = &clip.panels[i].image;
  if (options.compose) {
    CompositorOptions layout;
    layout.panel_width = options.panel_width;
    layout.panel_height = options.panel_height;
    layout.captions = captions;
    layout.guess_marked = guess_marked;
    layout.columns =
        options.columns == ClipOptions::kBalancedColumns
            ? (clip.panels.size() > 5 ? static_cast<int>(std::ceil(clip.panels.size() / 2.0)) : 0)
            : options.columns;
    const CurveSet& curves = options.curves;
    const bool strip = !curves.names.empty() || !curves.shaded.empty() || !curves.marks.empty();
    clip.compositor = std::make_unique<Compositor>(layout, strip ? &curves : nullptr);
  }
}

ClipRenderer::~ClipRenderer() = default;

int ClipRenderer::width() const {
  return impl_->compositor ? impl_->compositor->width() : impl_->options.panel_width;
}

int ClipRenderer::height() const {
  return impl_->compositor ? impl_->compositor->height() : impl_->options.panel_height;
}

const ClipTimeline& ClipRenderer::timeline() const { return impl_->timeline; }

double ClipRenderer::error_scale_mm() const { return impl_->error_max_mm; }

Image ClipRenderer::slate() const { return make_slate(width(), height(), impl_->options.slate); }

size_t ClipRenderer::panel_count() const { return impl_->panels.size(); }

const Image& ClipRenderer::panel_image(size_t i) const { return impl_->panels.at(i).image; }

const std::string& ClipRenderer::panel_caption(size_t i) const {
  return impl_->panels.at(i).spec.caption;
}

bool ClipRenderer::panel_shows(size_t i) const {
  const ClipPanel& p = impl_->panels.at(i).spec;
  return p.rig || !p.video.empty() || !p.image_pattern.empty() || p.error_of >= 0;
}

const Image& ClipRenderer::render_frame(int row, int run_index) {
  if (row < 0 || static_cast<size_t>(row) >= impl_->timeline.frames.size()) {
    throw std::out_of_range("clip: row " + std::to_string(row) + " of " +
                            std::to_string(impl_->timeline.frames.size()));
  }
  return impl_->render(row, run_index);
}

ClipStats ClipRenderer::run(const ClipRun& run) {
  Impl& clip = *impl_;
  clip.evaluate_seconds = clip.draw_seconds = clip.compose_seconds = 0;
  ClipStats stats;
  stats.occlusion_baked = clip.occlusion_baked;
  stats.occlusion_reused = clip.occlusion_reused;
  stats.occlusion_seconds = clip.occlusion_seconds;
  stats.occlusion_cache_folder = clip.occlusion_cache_folder;
  Image kept_frame;
  const int64_t total = static_cast<int64_t>(run.rows.size());
  if (run.lead_in && !run.rows.empty()) {
    const int64_t before = clip.timeline.frames.at(static_cast<size_t>(run.rows.front())) - 1;
    for (FrameSink* sink : run.sinks) sink->write(*run.lead_in, before);
  }
  for (size_t k = 0; k < run.rows.size(); ++k) {
    const int row = run.rows[k];
    const int64_t number = clip.timeline.frames.at(static_cast<size_t>(row));
    const bool sheet_wants = run.sheet && run.sheet->wants(number);
    const Image* frame = nullptr;
    std::string kept_file;
    if (!run.keep_directory.empty()) {
      kept_file =
          (fs::path(run.keep_directory) / format_frame_name(run.keep_pattern, number)).string();
      if (!fs::exists(kept_file)) kept_file.clear();
    }
    if (!kept_file.empty()) {
      ++stats.kept;
      if (!run.sinks.empty() || sheet_wants) {
        kept_frame = read_image(kept_file);
        frame = &kept_frame;
      }
    } else {
      frame = &render_frame(row, static_cast<int>(k));
      if (run.new_frames) run.new_frames->write(*frame, number);
      ++stats.rendered;
    }
    if (frame) {
      for (FrameSink* sink : run.sinks) sink->write(*frame, number);
      if (sheet_wants) run.sheet->write(*frame, number);
    }
    if (run.progress) run.progress(static_cast<int64_t>(k + 1), total);
  }
  if (run.new_frames) run.new_frames->finish();
  for (FrameSink* sink : run.sinks) sink->finish();
  if (run.sheet) run.sheet->finish();
  stats.evaluate_seconds = clip.evaluate_seconds;
  stats.draw_seconds = clip.draw_seconds;
  stats.compose_seconds = clip.compose_seconds;
  return stats;
}

}  // namespace render
