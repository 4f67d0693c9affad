// Render benchmark: the ICT-FaceKit head driven by a Live Link Face take, 512x512, 4x MSAA.
// Prints frames/s for render+readback of one panel (and --look flat against --look studio,
// interleaved in one process, with their ratio), each stage of a two-panel comparison clip
// measured alone (evaluate, render+readback, compose, encode), and the clip end to end with the
// encoder on its own thread; the ratio end-to-end / sum of stages says how well they overlap.
// Figures only: nothing here asserts a time.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "base/parallel.h"
#include "render/camera.h"
#include "render/clip.h"
#include "render/clip_outputs.h"
#include "render/compositor.h"
#include "render/frame_sink.h"
#include "render/gl_context.h"
#include "render/occlusion.h"
#include "render/renderer.h"
#include "render/timeline.h"
#include "rig/bind.h"
#include "rig/evaluator.h"
#include "rig/rig.h"
#include "sequence/channel_names.h"
#include "sequence/sequence_io.h"

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

static double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

int main(int argc, char** argv) {
  const std::string data = RIGMAP_SHARED_DATA;
  const std::string head = data + "/ict-facekit";
  const std::string take = data + "/livelinkface/S07-001.csv";
  const int frames = argc > 1 ? std::max(10, std::atoi(argv[1])) : 120;
  if (!fs::is_directory(head) || !fs::exists(take)) {
    std::printf("bench_render: skipped (needs %s and %s)\n", head.c_str(), take.c_str());
    return 0;
  }
  auto t = Clock::now();
  const rig::Rig rig = rig::load_rig(head);
  std::printf("load ICT-FaceKit: %.1f s, %zu vertices, %zu triangles, %zu shapes\n", since(t),
              rig.neutral().trimesh.n_vertices(), rig.neutral().trimesh.n_faces(),
              rig.shapes.size());
  const retarget::Sequence seq = retarget::read_sequence(take);
  const auto& names = rig.parameter_names();
  const auto binding = retarget::bind_channels(seq.channels, names);
  const int n = std::min(frames, seq.num_frames());
  std::vector<Eigen::VectorXd> params(n, rig.default_parameters());
  for (int r = 0; r < n; ++r) {
    for (size_t p = 0; p < names.size(); ++p) {
      if (binding.source_of_target[p] >= 0)
        params[r][p] = seq.values(r, binding.source_of_target[p]);
    }
  }
  std::printf("take %s: %d frames used, %d of %zu parameters bound, %.3f fps\n", take.c_str(), n,
              binding.num_bound(), names.size(), seq.fps);

  render::GlContext gl;
  std::printf("GL: %s\n", gl.renderer_string().c_str());
  const int size = 512;
  render::Renderer renderer(gl, {size, size, 4});
  const render::Camera camera = render::frame_camera(rig.neutral(), 1.0f, {});
  const render::Look look;
  rig::Evaluator evaluator(rig);

  // Stage: evaluate alone (posed meshes kept in a ring so render can run alone afterwards).
  t = Clock::now();
  for (int i = 0; i < n; ++i) evaluator.evaluate(params[i]);
  const double t_eval = since(t) / n;
  // Stage: render + readback alone (same posed mesh each frame; upload included).
  const rig::Mesh posed = evaluator.evaluate(params[n / 2]);
  render::Image image;
  renderer.draw(posed, camera, look);  // warm up (topology upload, shader compile)
  renderer.read(image);
  t = Clock::now();
  for (int i = 0; i < n; ++i) {
    renderer.draw(posed, camera, look);
    renderer.read(image);
  }
  const double t_render = since(t) / n;
  // Stage: the same with the studio look (the neutral's occlusion baked first, no cache), flat
  // and studio interleaved in rounds so that both see the same machine.
  t = Clock::now();
  const std::vector<float> occlusion = render::bake_occlusion(rig.neutral());
  const double t_bake = since(t);
  render::Renderer studio_renderer(gl, {size, size, 4});
  studio_renderer.set_occlusion(occlusion);
  const render::Look studio = render::studio_look();
  studio_renderer.draw(posed, camera, studio);
  studio_renderer.read(image);
  double t_flat_rounds = 0, t_studio_rounds = 0;
  for (int round = 0; round < 4; ++round) {
    t = Clock::now();
    for (int i = 0; i < n / 4; ++i) {
      renderer.draw(posed, camera, look);
      renderer.read(image);
    }
    t_flat_rounds += since(t);
    t = Clock::now();
    for (int i = 0; i < n / 4; ++i) {
      studio_renderer.draw(posed, camera, studio);
      studio_renderer.read(image);
    }
    t_studio_rounds += since(t);
  }
  const double t_flat = t_flat_rounds / (4 * (n / 4)), t_studio = t_studio_rounds / (4 * (n / 4));
  // Stage: compose two panels alone.
  render::CompositorOptions copt;
  copt.panel_width = copt.panel_height = size;
  copt.captions = {"source: ICT-FaceKit", "method"};
  const render::Compositor compositor(copt);
  render::Image frame;
  t = Clock::now();
  for (int i = 0; i < n; ++i) compositor.compose({&image, &image}, {i, i / 30.0, 30.0}, i, frame);
  const double t_compose = since(t) / n;
  // Stage: encode alone (same composed frame; on the calling thread).
  const std::string out = (fs::temp_directory_path() / "rigmap_bench_render.mp4").string();
  {
    render::VideoOptions vo;
    vo.path = out;
    vo.fps = render::fps_to_rational(seq.fps);
    auto sink = render::make_video_sink(frame.width, frame.height, vo);
    t = Clock::now();
    for (int i = 0; i < n; ++i) sink->write(frame, i);
    sink->finish();
  }
  const double t_encode = since(t) / n;

  // End to end: two panels (evaluate + render each), compose, encode on its own thread.
  render::Renderer renderer2(gl, {size, size, 4});
  rig::Evaluator evaluator2(rig);
  render::Image image2;
  {
    render::VideoOptions vo;
    vo.path = out;
    vo.fps = render::fps_to_rational(seq.fps);
    auto sink = render::make_threaded_sink(render::make_video_sink(frame.width, frame.height, vo));
    t = Clock::now();
    for (int i = 0; i < n; ++i) {
      renderer.draw(evaluator.evaluate(params[i]), camera, look);
      renderer.read(image);
      renderer2.draw(evaluator2.evaluate(params[n - 1 - i]), camera, look);
      renderer2.read(image2);
      compositor.compose({&image, &image2}, {i, i / 30.0, 30.0}, i, frame);
      sink->write(frame, i);
    }
    sink->finish();
  }
  const double t_total = since(t) / n;

  // The same clip through the clip renderer (render/clip.h), as `compare` and `run` render it.
  {
    retarget::Sequence clip_track = seq;
    clip_track.values.conservativeResize(n, Eigen::NoChange);
    clip_track.frames.resize(static_cast<size_t>(n));
    if (!clip_track.timecodes.empty()) clip_track.timecodes.resize(static_cast<size_t>(n));
    const rig::BoundTrack bound = rig::bind_track(clip_track, rig, take);
    render::ClipOptions options;
    options.panel_width = options.panel_height = size;
    std::vector<render::ClipPanel> panels(2);
    panels[0].caption = "source: ICT-FaceKit";
    panels[0].rig = &rig;
    panels[0].parameters = bound.parameters;
    panels[1].caption = "method";
    panels[1].rig = &rig;
    panels[1].parameters = bound.parameters.colwise().reverse();
    render::ClipRenderer clip(gl, panels, render::timeline_of(clip_track), options);
    render::ClipOutputOptions output;
    output.video = out;
    output.video_fps = seq.fps;
    const render::ClipOutputs outputs =
        render::make_clip_outputs(output, clip.width(), clip.height());
    render::ClipRun run;
    for (int i = 0; i < n; ++i) run.rows.push_back(i);
    outputs.attach(run);
    t = Clock::now();
    clip.run(run);
  }
  const double t_clip = since(t) / n;
  fs::remove(out);
  const double sum = 2 * t_eval + 2 * t_render + t_compose + t_encode;

  std::printf("\n| stage (%dx%d, 4x MSAA, %d frames) | ms/frame | frames/s |\n", size, size, n);
  std::printf("| --- | ---: | ---: |\n");
  std::printf("| evaluate (one rig) | %.2f | %.1f |\n", 1e3 * t_eval, 1 / t_eval);
  std::printf("| render + readback (one panel) | %.2f | %.1f |\n", 1e3 * t_render, 1 / t_render);
  std::printf("| render + readback, --look flat (interleaved) | %.2f | %.1f |\n", 1e3 * t_flat,
              1 / t_flat);
  std::printf("| render + readback, --look studio (interleaved) | %.2f | %.1f |\n", 1e3 * t_studio,
              1 / t_studio);
  std::printf("| compose (two panels, %dx%d) | %.2f | %.1f |\n", frame.width, frame.height,
              1e3 * t_compose, 1 / t_compose);
  std::printf("| encode x264 veryfast crf 18 | %.2f | %.1f |\n", 1e3 * t_encode, 1 / t_encode);
  std::printf("| sum of stages, two panels | %.2f | %.1f |\n", 1e3 * sum, 1 / sum);
  std::printf("| two-panel clip end to end | %.2f | %.1f |\n", 1e3 * t_total, 1 / t_total);
  std::printf("| two-panel clip through render::ClipRenderer | %.2f | %.1f |\n", 1e3 * t_clip,
              1 / t_clip);
  std::printf(
      "\nend to end / sum of stages: %.2f (target <= 1.5); targets: render+readback >= 25 "
      "frames/s, clip >= 10 frames/s\n",
      t_total / sum);
  std::printf("clip renderer / hand-written loop, end to end: %.2f\n", t_clip / t_total);
  std::printf(
      "studio / flat render rate: %.3f (target >= 0.90); occlusion bake of the neutral: %.2f s on "
      "%d threads\n",
      t_flat / t_studio, t_bake, rigmap::worker_threads());
  return 0;
}
