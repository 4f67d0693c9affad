// The inputs of `rigmap eval` by either protocol (eval_inputs.h).
#include "pipeline/eval_inputs.h"

#include <cstdio>
#include <sstream>

#include "pipeline/report.h"
#include "retarget/evaluation_inputs.h"
#include "rig/bind.h"
#include "rig/builtin_performance.h"
#include "rig/rig.h"
#include "rig/sequence_source.h"
#include "sequence/sequence_io.h"

namespace pipeline {

namespace {

std::string short_number(double v) {
  char s[64];
  std::snprintf(s, sizeof s, "%.4g", v);
  return s;
}

// As an ostream writes it (6 significant digits).
std::string stream_number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

retarget::Sequence read_source(const EvalOptions& o) {
  const retarget::Sequence take = rig::load_sequence(o.source, o.read);
  retarget::check_solver_range(take, o.source);
  return retarget::every_kth_frame(take, o.every);
}

std::string source_line(const EvalOptions& o, const retarget::Sequence& source) {
  return "source: " + o.source + " (" + std::to_string(source.num_frames()) + " frames" +
         (o.every > 1 ? ", every " + std::to_string(o.every) + "th frame of the take" : "") + ", " +
         std::to_string(source.num_channels()) + " channels)";
}

}  // namespace

EvaluationInputs parameter_protocol(const EvalOptions& o, const GlobalOptions& global) {
  EvaluationInputs in;
  in.source = read_source(o);
  const retarget::Sequence truth = o.truth == "builtin:artist" ? rig::builtin_artist_pose(in.source)
                                                               : rig::load_sequence(o.truth);
  in.truth = retarget::truth_for_frames(in.source, truth, o.truth);
  in.outputs = truth.channels;
  in.brow_outputs = retarget::mouth_or_brow_channels(in.outputs, true);
  in.setup_lines = {source_line(o, in.source),
                    "truth: " + o.truth + " (" + std::to_string(in.truth.cols()) + " channels)"};
  const std::string rig = !o.truth_rig.empty()          ? o.truth_rig
                          : o.truth == "builtin:artist" ? "builtin:ict-character"
                                                        : "";
  if (!rig.empty()) {
    rig::LoadOptions load_options;
    load_options.data_root = data_root_or_default(o.data_root);
    in.rig = std::make_unique<rig::Rig>(rig::load_rig(rig, load_options));
    rig::bind_track(truth, *in.rig, o.truth);  // refuses a truth that drives nothing of the rig
    in.setup_lines.push_back("truth's rig (the error views): " + rig);
  }
  say(global, "rigmap: eval: parameter protocol, " + std::to_string(in.source.num_frames()) +
                  " frames, " + std::to_string(in.source.num_channels()) + " source channels, " +
                  std::to_string(in.truth.cols()) + " truth channels");
  return in;
}

EvaluationInputs mesh_protocol(const EvalOptions& o, const GlobalOptions& global) {
  EvaluationInputs in;
  in.source = read_source(o);
  rig::LoadOptions load_options;
  load_options.data_root = data_root_or_default(o.data_root);
  const rig::Rig actor = rig::load_rig(o.actor, load_options);
  rig::Rig character = rig::load_rig(o.character, load_options);
  int bound = 0;
  const Eigen::MatrixXd actor_parameters =
      rig::actor_parameters(actor, in.source, "--source " + o.source, &bound);
  say(global, "rigmap: eval: mesh protocol, " + std::to_string(bound) + " of " +
                  std::to_string(actor.parameter_names().size()) + " actor parameters bound");
  rig::MeshProtocolOptions protocol_options;
  protocol_options.vertex_every = o.vertex_every;
  protocol_options.unit_mm = o.unit_mm;
  Progress progress(global, "solve ground truth", in.source.num_frames());
  protocol_options.progress = [&](int done) { progress.update(done); };
  in.mesh = std::make_unique<rig::MeshProtocol>(actor, character, actor_parameters, in.source.valid,
                                                protocol_options);
  progress.finish();
  in.truth = in.mesh->truth();
  in.outputs = character.parameter_names();
  in.brow_outputs = rig::brow_parameters(character);
  const rig::VertexErrors floor = in.mesh->fit_floor();
  in.setup_lines = {
      source_line(o, in.source),
      "actor: " + o.actor + "; character: " + o.character + " (" + std::to_string(in.truth.cols()) +
          " controls; truth = rig-space solve of the transferred actor mesh)",
      "vertex errors over the character's " + std::to_string(in.mesh->scored_vertices()) +
          " face-region vertices on " + std::to_string(in.mesh->scored_frames()) +
          " frames (every " + std::to_string(o.vertex_every) +
          "), in mm (1 mesh unit = " + stream_number(o.unit_mm) + " mm)",
      "fit floor (the character's best pose vs the true mesh): mean " +
          short_number(floor.mean_mm) + " mm, max " + short_number(floor.max_mm) + " mm"};
  if (o.smoothness > 0.0) in.notes.push_back("--smoothness is used by `rigmap solve` only");
  if (!o.truth_rig.empty()) throw UsageError("--truth-rig: the mesh protocol poses --character");
  in.rig = std::make_unique<rig::Rig>(std::move(character));
  return in;
}

}  // namespace pipeline
