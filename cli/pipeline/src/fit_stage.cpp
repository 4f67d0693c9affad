// The fit stage of `rigmap run`: the examples (a file, or frames suggested and posed by the
// built-in artist), each method fitted and applied to the source, its model and track written,
// and clip.json for the render stage.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>

#include "pipeline/manifest.h"
#include "pipeline/stages.h"
#include "retarget/extrapolation.h"
#include "retarget/fit_track.h"
#include "retarget/labelled_frames.h"
#include "retarget/model_io.h"
#include "retarget/suggest.h"
#include "retarget/suggest_strategies.h"
#include "retarget/tracks.h"
#include "rig/bind.h"
#include "rig/builtin_performance.h"
#include "rig/gltf_clip.h"
#include "rig/sequence_source.h"
#include "sequence/error.h"
#include "sequence/sequence_io.h"

namespace pipeline {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct Examples {
  std::vector<int> rows;   // rows of the source
  Eigen::MatrixXd values;  // l x n
  std::vector<std::string> channels;
};

Examples load_examples(const JobSpec& job, const retarget::Sequence& src, const RunOptions& options,
                       Manifest& manifest) {
  Examples examples;
  retarget::Sequence labels;
  if (job.suggest_examples > 0) {
    examples.rows = retarget::suggest_frames(src.values, job.suggest_examples, src.valid, {},
                                             retarget::SuggestOptions{});  // the default strategy
    // The artist's poses come in frame order.
    std::sort(examples.rows.begin(), examples.rows.end());
    labels = rig::builtin_artist_pose(src, examples.rows);
    const std::string path = (fs::path(options.out_dir) / "examples.csv").string();
    retarget::write_sequence(labels, path);
    manifest.add_output(path, options.out_dir);
    std::string list;
    for (int r : examples.rows) list += " " + std::to_string(src.frames[r]);
    say(options, "suggest: posed frames" + list + " (" + job.artist + ")");
  } else {
    const std::string path = resolve(job, job.examples);
    retarget::ReadOptions any_order;
    any_order.any_frame_order = true;  // as posed, in any order
    labels = rig::load_sequence(path, any_order);
    retarget::check_solver_range(labels, path);
    manifest.add_input("examples", path);
    examples.rows = retarget::labelled_rows(src, labels, path, resolve(job, job.source));
  }
  examples.values = labels.values;
  examples.channels = labels.channels;
  return examples;
}

}  // namespace

void fit_stage(const JobSpec& job, const RunOptions& options, const retarget::Sequence& src,
               Manifest& manifest) {
  const auto start = std::chrono::steady_clock::now();
  const Examples examples = load_examples(job, src, options, manifest);
  const auto slugs = method_slugs(job);
  fs::create_directories(fs::path(options.out_dir) / job.models_dir);
  fs::create_directories(fs::path(options.out_dir) / job.tracks_dir);
  // The character, for the glTF clips (outputs.gltf).
  rig::Rig character;
  if (!job.gltf_dir.empty()) {
    fs::create_directories(fs::path(options.out_dir) / job.gltf_dir);
    character = rig::load_rig(resolve(job, job.character), rig_options(job));
  }
  json fitted = json::array();
  // auto knows the character: its outputs clamp to the controls' ranges.
  rig::ChannelRanges ranges;
  for (const JobMethod& m : job.methods) {
    if (m.name != "auto" || !ranges.min.empty()) continue;
    ranges = rig::channel_ranges(rig::load_rig(resolve(job, job.character), rig_options(job)),
                                 examples.channels);
  }
  {  // every method's adjustments name outputs of the examples: checked before the first fit
    std::vector<std::string> problems;
    for (size_t i = 0; i < job.methods.size(); ++i) {
      try {
        retarget::bind_adjustments(method_settings(job.methods[i], i, problems).spec.adjustments,
                                   examples.channels);
      } catch (const retarget::InputError& e) {
        problems.push_back(e.what());
      }
    }
    if (!problems.empty()) throw_job_problems(job, problems);
  }
  for (size_t i = 0; i < job.methods.size(); ++i) {
    const auto method_start = std::chrono::steady_clock::now();
    double smooth_seconds = 0;
    std::vector<std::string> problems;
    const retarget::MethodSettings settings = method_settings(job.methods[i], i, problems);
    if (!problems.empty()) throw_job_problems(job, problems);
    retarget::FitSpec spec = settings.spec;
    smooth_seconds = settings.smooth_seconds;
    // Hand-made maps: method mapping's, auto's prior.
    for (const auto& [file, map] : {std::make_pair(job.methods[i].mapping, &spec.mapping),
                                    std::make_pair(job.methods[i].prior, &spec.prior)}) {
      if (file.empty()) continue;
      *map = retarget::read_linear_map(resolve(job, file));
      manifest.add_input("map", resolve(job, file));
    }
    spec.auto_options.rig_min = ranges.min;
    spec.auto_options.rig_max = ranges.max;
    spec.neutral = job.neutral;
    const retarget::FittedMethod result =
        retarget::fit_method(src, examples.rows, examples.values, examples.channels, spec,
                             resolve(job, job.source));  // a bad neutral: before the first fit
    for (const retarget::LinearMap* map : {&spec.mapping, &spec.prior}) {
      for (const std::string& line :
           retarget::unbound_map_warnings(*map, src.channels, examples.channels)) {
        say(options, "fit: " + slugs[i] + ": warning: " + line);
      }
    }
    const retarget::Model& model = result.model;
    const Eigen::MatrixXd applied =
        retarget::apply_to_track(model, src.values, src, smooth_seconds);
    const retarget::ModelFileNotes notes =
        retarget::model_notes(result, smooth_seconds, job.methods[i].caption);

    // Invalid frames hold the nearest valid frame's result.
    const retarget::Sequence track = retarget::output_track(src, applied, examples.channels);
    const fs::path base = fs::path(options.out_dir);
    const std::string model_path = (base / job.models_dir / (slugs[i] + ".json")).string();
    const std::string csv_path = (base / job.tracks_dir / (slugs[i] + ".csv")).string();
    const std::string anim_path = (base / job.tracks_dir / (slugs[i] + ".anim")).string();
    retarget::save_model(model, model_path, notes);
    retarget::write_sequence(track, csv_path);
    retarget::WriteOptions anim;
    anim.node = "rig";
    retarget::write_sequence(track, anim_path, anim);
    for (const auto& path : {model_path, csv_path, anim_path}) {
      manifest.add_output(path, options.out_dir);
    }
    if (!job.gltf_dir.empty()) {
      const std::string glb_path = (base / job.gltf_dir / (slugs[i] + ".glb")).string();
      rig::write_gltf_clip(character, track, csv_path, glb_path);
      manifest.add_output(glb_path, options.out_dir);
    }
    char line[256];
    std::snprintf(line, sizeof line, "fit: %-20s %6.2f s%s", slugs[i].c_str(),
                  seconds_since(method_start),
                  model.svr_converged ? "" : "  (SMO stopped before --tol)");
    say(options, line);
    fitted.push_back({{"method", job.methods[i].name}, {"model", model_path}, {"track", csv_path}});
    if (options.progress) {
      options.progress("fit", static_cast<int64_t>(i + 1),
                       static_cast<int64_t>(job.methods.size()));
    }
  }
  ClipInfo clip;
  clip.fps = src.fps;
  try {
    const Eigen::VectorXd flag = retarget::extrapolation(src.values, examples.rows, src.valid);
    clip.extrapolation.assign(flag.data(), flag.data() + flag.size());
  } catch (const retarget::InputError& e) {
    // Too few distinct labelled frames to measure a spread: no flags, nothing is marked.
    say(options, std::string("fit: no extrapolation flags: ") + e.what());
  }
  for (int r : examples.rows) clip.labelled.push_back(src.frames[r]);
  for (int r : job_rows(job, src.frames, clip.extrapolation, job_selection(job)))
    clip.frames.push_back(src.frames[r]);
  clip.frames_dir = job.frames_dir.empty() ? "frames" : job.frames_dir;
  set_clip_sound(job, src, clip);
  clip.review = clip_review_of(job);
  write_clip_info(clip, (fs::path(options.out_dir) / "clip.json").string());
  manifest.set(
      "fit",
      {{"seconds", seconds_since(start)}, {"methods", fitted}, {"labelled_frames", clip.labelled}});
}

}  // namespace pipeline
