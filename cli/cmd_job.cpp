// rigmap subcommands: demo, run, encode.
#include <filesystem>

#include "base/atomic_file.h"
#include "commands.h"
#include "pipeline/frame_selection.h"
#include "pipeline/job.h"
#include "pipeline/run_job.h"

namespace cli {

using pipeline::encode_clip;
using pipeline::EncodeOptions;
using pipeline::JobSpec;
using pipeline::parse_frame_range;
using pipeline::parse_shard;
using pipeline::read_job;
using pipeline::run_job;
using pipeline::RunOptions;
namespace fs = std::filesystem;

namespace {

// The job `rigmap demo` runs: the built-in performance on the compact ICT actor retargeted onto
// the compact stylised ICT character (builtin:ict-character, posed by the built-in artist) by the
// report's three methods and rigmap's default (auto), from 10 frames suggested by the default
// strategy.
JobSpec demo_job(const std::string& data) {
  JobSpec job;
  job.suggest_examples = 10;
  job.artist = "builtin:artist";
  job.methods = {{"svr-none-rbf", "SVR", nullptr},
                 {"svr-laplacian-rbf", "SVR + Laplacian", nullptr},
                 {"svr-lle-rbf", "SVR + LLE", nullptr},
                 {"auto", "rigmap default (auto)", nullptr}};
  job.plot = {"mouth_open"};
  job.width = 256;
  job.height = 256;
  if (data.empty()) {
    job.source = "builtin:performance";
    job.source_rig = "builtin:ict-actor";     // the compact ICT actor checked into rig/data
    job.character = "builtin:ict-character";  // the stylised character checked into rig/data
  } else {
    // The real faces: the ICT-FaceKit head as the actor, an ICT identity variant with a slider
    // rig as the character, a real Live Link Face take (its first 20 seconds).
    const fs::path root = fs::absolute(data).lexically_normal();
    job.data_root = root.string();
    job.source = (root / "livelinkface" / "apfel.csv").string();
    job.source_rig = (root / "ict-facekit").string();
    job.character = fs::absolute(RIGMAP_RIG_DATA_DIR "/ict-character.rig.json").string();
    job.frames = "0-599";
  }
  return job;
}

void add_selection_options(CLI::App* cmd, std::string& frames, std::string& shard, int& every) {
  cmd->add_option("--frames", frames,
                  "Render only source frames A-B (inclusive frame numbers, e.g. 100-199)");
  cmd->add_option("--shard", shard,
                  "Render shard I of N (0-based, e.g. 3/8): a contiguous, deterministic slice of "
                  "the selected frames; join shards with `rigmap encode`");
  cmd->add_option("--every", every, "Render every Nth selected frame")->check(CLI::PositiveNumber);
}

RunOptions run_options(const GlobalOptions& global, const std::string& out,
                       const std::string& stage, const std::string& frames,
                       const std::string& shard, int every, bool force) {
  RunOptions run;
  run.out_dir = out;
  run.stage = stage;
  run.force = force;
  run.global = global;
  if (!frames.empty()) parse_frame_range(frames, run.selection);
  if (!shard.empty()) parse_shard(shard, run.selection);
  run.selection.every = every;
  return run;
}

}  // namespace

void add_job_commands(CLI::App& app, const GlobalOptions& global) {
  {
    struct DemoArgs {
      std::string out = "rigmap-demo", data, gl = "osmesa",
                  look = render::look_style_name(render::kDefaultLookStyle);
      int size = 0;
    };
    auto args = std::make_shared<DemoArgs>();
    CLI::App* cmd = app.add_subcommand(
        "demo",
        "Run the main job on built-in data: the compact ICT actor performs a built-in take, 10 "
        "frames are suggested and posed by a built-in artist, svr, svr+laplacian, svr+lle and "
        "auto (rigmap's default) are fitted, and a comparison clip is rendered (comparison.mp4, "
        "PNG frames, tracks as CSV and .anim, models, a contact sheet, job.json and "
        "manifest.json). "
        "`rigmap run DIR/job.json` reproduces it.");
    cmd->add_option("-o,--output", args->out, "Output folder")->capture_default_str();
    cmd->add_option("--data", args->data,
                    "Use the real data in this folder instead (../shared/data: the ICT-FaceKit "
                    "head, an ICT identity character, a Live Link Face take)");
    cmd->add_option("--size", args->size, "Panel size in pixels (square; default 256)");
    cmd->add_option("--gl", args->gl, "OpenGL back end: osmesa or egl")->capture_default_str();
    cmd->add_option("--look", args->look,
                    "studio (the lights with the rig's baked ambient occlusion, kept in "
                    "RIGMAP_CACHE_DIR when set) or flat (the lights alone)")
        ->capture_default_str();
    cmd->callback([args, &global] {
      JobSpec job = demo_job(args->data);
      if (args->size > 0) job.width = job.height = args->size;
      job.gl = args->gl;
      job.look = args->look;
      fs::create_directories(args->out);
      const std::string job_path = (fs::path(args->out) / "job.json").string();
      {
        rigmap::AtomicFile f(job_path);
        f.stream() << job.to_json().dump(2) << '\n';
        f.commit();
      }
      job = read_job(job_path);  // what `rigmap run` will read: the same checks, the same job
      RunOptions run;
      run.out_dir = args->out;
      run.global = global;
      run_job(job, run);
      if (!global.quiet) {
        std::printf(
            "demo: %s/comparison.mp4 (frames in %s/frames, tracks in %s/tracks, sheet %s/"
            "sheet.png); rerun with: rigmap run %s\n",
            args->out.c_str(), args->out.c_str(), args->out.c_str(), args->out.c_str(),
            job_path.c_str());
      }
    });
  }
  {
    struct RunArgs {
      std::string job, out, stage = "all", frames, shard, inputs_under;
      int every = 1;
      bool force = false;
    };
    auto args = std::make_shared<RunArgs>();
    CLI::App* cmd = app.add_subcommand(
        "run",
        "Run a job file: fit the methods on the source and examples (stage fit), then render the "
        "comparison clip (stage render). On a farm: run `--stage fit` once, then `--stage render "
        "--shard I/N` as N tasks, then `rigmap encode DIR -o clip.mp4`. A rerun skips frames that "
        "are complete.");
    cmd->add_option("job", args->job, "The job file (JSON; see docs/jobs.md)")->required();
    cmd->add_option("-o,--output", args->out, "Output folder (default: the job file's folder)");
    cmd->add_option("--stage", args->stage, "fit, render or all")
        ->check(CLI::IsMember({"fit", "render", "all"}))
        ->capture_default_str();
    add_selection_options(cmd, args->frames, args->shard, args->every);
    cmd->add_flag("--force", args->force, "Redo frames that are already complete");
    cmd->add_option(
        "--inputs-under", args->inputs_under,
        "Refuse the job unless every input it names (sequences, rigs and their meshes, "
        "examples, data_root, video, audio) resolves under this folder; nothing outside it "
        "is read");
    cmd->callback([args, &global] {
      pipeline::run_job_file(args->job,
                             run_options(global, args->out, args->stage, args->frames, args->shard,
                                         args->every, args->force),
                             args->inputs_under);
    });
  }
  {
    struct EncodeArgs {
      std::string dir, out;
      EncodeOptions options;
    };
    auto args = std::make_shared<EncodeArgs>();
    CLI::App* cmd = app.add_subcommand(
        "encode",
        "Join the rendered frames of a run (all shards) into a video (H.264 MP4 or .mov, or ProRes "
        ".mov) at the source's frame rate. Refuses, listing them, when frames are missing.");
    cmd->add_option("dir", args->dir, "The run's output folder (it holds clip.json)")->required();
    cmd->add_option("-o,--output", args->out, "The video to write (.mp4 or .mov)")->required();
    cmd->add_option("--codec", args->options.codec,
                    "Video codec: h264, or prores (422 HQ 10-bit, .mov)")
        ->capture_default_str()
        ->check(CLI::IsMember({"h264", "prores"}));
    cmd->add_option("--crf", args->options.crf, "x264 constant rate factor (0-51)")
        ->check(CLI::Range(0, 51))
        ->capture_default_str();
    cmd->add_option("--preset", args->options.preset, "x264 preset")->capture_default_str();
    cmd->callback([args, &global] {
      args->options.global = global;
      encode_clip(args->dir, args->out, args->options);
      if (!global.quiet) std::printf("encode: wrote %s\n", args->out.c_str());
    });
  }
}

}  // namespace cli
