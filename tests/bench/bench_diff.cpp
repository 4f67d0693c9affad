// `rigmap diff` benchmark: two clips of N frames (default 240) at 512 x 512, PNG written as
// `rigmap run` writes its frames (compression 1), a shaded ball on a grey ground. Prints the
// wall time of the whole `rigmap diff` work (run_diff: pairing, reading, comparing with idiff's
// figures and SSIM, the report) for identical clips (byte-identical files are not decoded), for
// a clip whose every 10th frame changed (report with images, failing.mp4, JUnit), and for a clip
// whose every frame differs by one level in one pixel (every frame decoded and compared), and,
// as the baseline in the same process, the time to only decode two clips' PNGs with the same
// threads. Figures only: nothing asserts a
// time. Usage: bench_diff [frames] [threads]
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "pipeline/diff.h"
#include "render/clip_diff.h"
#include "render/frame_sink.h"
#include "render/image_io.h"

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

static double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

static render::Image ball(int size, int frame, bool changed) {
  render::Image im(size, size, {0.35f, 0.36f, 0.38f});
  const double cx = size * (0.5 + 0.1 * std::sin(frame * 0.05)), cy = size * 0.45, r = size * 0.3;
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const double dx = (x - cx) / r, dy = (y - cy) / r, d2 = dx * dx + dy * dy;
      if (d2 > 1) continue;
      const double nz = std::sqrt(1 - d2);
      const double light = std::max(0.0, -0.4 * dx - 0.5 * dy + 0.77 * nz);
      uint8_t* p = im.pixel(x, y);
      p[0] = render::to_byte(static_cast<float>(0.15 + 0.8 * light));
      p[1] = render::to_byte(static_cast<float>(0.10 + 0.6 * light));
      p[2] = render::to_byte(static_cast<float>(0.08 + 0.5 * light));
    }
  }
  if (changed) render::fill_rect(im, size / 2, size / 2, 24, 12, {0.9f, 0.2f, 0.2f});
  return im;
}

int main(int argc, char** argv) {
  const int frames = argc > 1 ? std::max(10, std::atoi(argv[1])) : 240;
  const int threads = argc > 2 ? std::max(1, std::atoi(argv[2])) : 2;
  const int size = 512;
  const fs::path dir =
      fs::temp_directory_path() / ("rigmap_bench_diff_" + std::to_string(getpid()));
  fs::remove_all(dir);
  render::ImageWriteOptions w;
  w.png_compression = 1;
  for (const char* side : {"expected", "same", "changed", "all"})
    fs::create_directories(dir / side);
  for (int i = 0; i < frames; ++i) {
    const std::string name = render::format_frame_name("frame_%05d.png", i);
    const render::Image im = ball(size, i, false);
    render::write_image(im, (dir / "expected" / name).string(), w);
    fs::copy_file(dir / "expected" / name, dir / "same" / name);
    render::write_image(i % 10 == 3 ? ball(size, i, true) : im, (dir / "changed" / name).string(),
                        w);
    render::Image nudged = im;  // every frame one level off in one pixel: all decoded
    nudged.pixel(i % size, size / 2)[1] ^= 1;
    render::write_image(nudged, (dir / "all" / name).string(), w);
  }
  std::printf("bench_diff: %d frames of %dx%d a side, %d threads, %u cores\n", frames, size, size,
              threads, std::thread::hardware_concurrency());

  // Baseline: decoding both sides' PNGs, nothing else, with the same threads.
  auto t = Clock::now();
  {
    std::atomic<int> next{0};
    auto work = [&] {
      for (int i; (i = next++) < frames;) {
        const std::string name = render::format_frame_name("frame_%05d.png", i);
        render::read_image((dir / "expected" / name).string());
        render::read_image((dir / "same" / name).string());
      }
    };
    std::vector<std::thread> pool;
    for (int k = 1; k < threads; ++k) pool.emplace_back(work);
    work();
    for (auto& th : pool) th.join();
  }
  const double decode = since(t);

  // One pair, one thread: what a frame's figures cost.
  {
    const render::Image a = ball(size, 1, false), b = ball(size, 1, true);
    const int reps = 20;
    t = Clock::now();
    for (int k = 0; k < reps; ++k) render::compare_images(a, b, {});
    const double all = since(t) / reps;
    t = Clock::now();
    for (int k = 0; k < reps; ++k) render::ssim(a, b);
    const double s = since(t) / reps;
    std::printf("one frame, one thread: compare_images %.2f ms (of which SSIM %.2f ms)\n",
                1e3 * all, 1e3 * s);
  }

  pipeline::GlobalOptions quiet;
  quiet.quiet = true;
  pipeline::DiffOptions o;
  o.expected = (dir / "expected").string();
  o.actual = (dir / "same").string();
  o.report_dir = (dir / "report_same").string();
  o.threads = threads;
  t = Clock::now();
  pipeline::run_diff(o, quiet);
  const double same = since(t);

  o.actual = (dir / "changed").string();
  o.report_dir = (dir / "report_changed").string();
  o.junit = (dir / "junit.xml").string();
  t = Clock::now();
  int code = 0;
  try {
    pipeline::run_diff(o, quiet);
  } catch (const pipeline::DifferenceFound&) {
    code = 4;  // rigmap diff's exit code for a difference
  }
  const double changed = since(t);

  o.actual = (dir / "all").string();
  o.report_dir = (dir / "report_all").string();
  o.junit.clear();
  o.thresholds.fail = 0.01;  // the nudges pass: compared, decoded, not shown
  t = Clock::now();
  pipeline::run_diff(o, quiet);
  const double all = since(t);

  std::printf("decode only (baseline)               %6.2f s  %6.1f frames/s\n", decode,
              frames / decode);
  std::printf("rigmap diff, identical clips         %6.2f s  %6.1f frames/s  %.2fx the decode\n",
              same, frames / same, same / decode);
  std::printf(
      "rigmap diff, every 10th frame fails  %6.2f s  %6.1f frames/s  %.2fx the decode "
      "(exit %d; report, 24 frames of images, failing.mp4, JUnit)\n",
      changed, frames / changed, changed / decode, code);
  std::printf(
      "rigmap diff, every frame differs     %6.2f s  %6.1f frames/s  %.2fx the decode "
      "(every frame decoded and compared; all pass --fail 0.01)\n",
      all, frames / all, all / decode);
  std::printf(
      "target: %d frames in <= 5 s: %s (identical), %s (failing), %s (every frame "
      "differs)\n",
      frames, same <= 5 ? "met" : "NOT met", changed <= 5 ? "met" : "NOT met",
      all <= 5 ? "met" : "NOT met");
  fs::remove_all(dir);
  return 0;
}
