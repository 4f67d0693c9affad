// rigmap diff: compare rendered frames (or parameter tracks) with a reference, for CI.
#include <memory>

#include "commands.h"
#include "pipeline/diff.h"

namespace cli {

using pipeline::DiffOptions;
using pipeline::run_diff;

void add_diff_commands(CLI::App& app, const GlobalOptions& global) {
  auto o = std::make_shared<DiffOptions>();
  CLI::App* cmd = app.add_subcommand(
      "diff",
      "Compare ACTUAL with EXPECTED frame by frame, as OpenImageIO's idiff compares two images "
      "(mean, RMS, PSNR, max error and its pixel, the share over the threshold, SSIM; idiff's "
      "thresholds and verdicts), or two parameter tracks (CSV, .anim) channel by channel. Each "
      "side: a folder of frames, a frame_%05d.png pattern, a video, an image, or a job's output "
      "folder (its frames and tracks). Writes a report folder (report.html, report.json, diff "
      "and heat-map images, failing.mp4) with -o and JUnit XML with --junit. Exit codes: 0 pass "
      "(or warn), 4 differs beyond the thresholds, 2 bad input (an unreadable image), 1 bad "
      "command line, 3 a write failed.");
  cmd->add_option("expected", o->expected, "The reference: frames, a video, a job folder, a track")
      ->required();
  cmd->add_option("actual", o->actual, "The new frames (or track), the same kinds")->required();
  cmd->add_option("-o,--output", o->report_dir, "Report folder (report.html, report.json, images)");
  cmd->add_option("--junit", o->junit, "Write JUnit XML here: one test case per frame and track");
  auto& t = o->thresholds;
  cmd->add_option("--fail", t.fail,
                  "idiff -fail: a pixel fails when a channel differs by more (0-1)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--failpercent", t.fail_percent,
                  "idiff -failpercent: the frame fails when more than this % of pixels fail")
      ->check(CLI::Range(0.0, 100.0))
      ->capture_default_str();
  cmd->add_option("--hardfail", t.hard_fail,
                  "idiff -hardfail: the frame fails when any channel differs by more")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--allowfailures", t.allow_failures,
                  "idiff -allowfailures: this many failing pixels always pass")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--warn", t.warn, "idiff -warn: per-channel warning threshold (0-1)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--warnpercent", t.warn_percent, "idiff -warnpercent")
      ->check(CLI::Range(0.0, 100.0))
      ->capture_default_str();
  cmd->add_option("--hardwarn", t.hard_warn, "idiff -hardwarn")->check(CLI::NonNegativeNumber);
  cmd->add_flag("--fail-missing", o->fail_missing,
                "Missing and extra frames (and tracks) fail the comparison (default: they warn)");
  cmd->add_option("--tolerance", o->tolerance, "Parameter tracks: per-channel absolute tolerance")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option(
         "--images", o->image_frames,
         "Frames that did not pass shown with images in the report, the worst first (0 = all)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--scale", o->diff_scale, "Diff images: |a - b| x this")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_flag("!--no-video", o->video, "Do not write failing.mp4");
  cmd->add_option("--threads", o->threads, "Worker threads (0 = all cores)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--update", o->update,
                "Bless ACTUAL as the new EXPECTED when they differ (or EXPECTED does not exist): "
                "the reference folder is replaced in one step, never half");
  cmd->callback([o, &global] {
    if (o->rebless.empty()) {
      o->rebless = "rigmap diff " + o->expected + " " + o->actual + " --update";
    }
    run_diff(*o, global);
  });
}

}  // namespace cli
