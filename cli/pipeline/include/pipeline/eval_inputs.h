#pragma once
// What `rigmap eval` scores against: the source, the truth and the report's lines about them, by
// the parameter protocol (a truth track) or the mesh protocol (rig/mesh_protocol.h).

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "pipeline/global.h"
#include "rig/mesh_protocol.h"
#include "rig/rig.h"
#include "sequence/sequence.h"
#include "sequence/sequence_io.h"

namespace pipeline {

struct EvalOptions {
  std::string source, truth, actor, character, data_root, out_dir;
  std::string mapping, prior;  // hand-made maps: method mapping's, auto's prior
  std::vector<int> labels = {4, 6, 8, 10, 12, 15, 20, 30};
  std::vector<std::string> selection = {"suggested", "random"};
  int seeds = 10;
  std::vector<std::string> methods;
  std::string strategy = "medoids";  // the "suggested" selection: suggest's default strategy
  int every = 1;                     // use every k-th source frame
  int vertex_every = 1;              // mesh protocol: vertex errors on every k-th frame
  double unit_mm = 10.0;             // mesh units in mm (ICT-FaceKit and the built-in faces: cm)
  double smoothness = 0.0;
  retarget::ReadOptions read;  // --fps, --scale, --min-confidence, --face (add_source_flags)
  int lag = 5;
  // The error views (pipeline/eval_views.h): how many frames (0: none), which methods (empty: the
  // best three), the tile size in pixels, the GL back end, and the rig the parameter protocol's
  // truth poses (default builtin:ict-character for builtin:artist).
  int views = 4;
  std::vector<std::string> view_methods;
  int view_size = 192;
  std::string gl = "osmesa";
  std::string truth_rig;
  std::vector<std::string> argv;  // for the report
};

// What both protocols give the evaluation: the source's channels X, the truth T, the names of
// T's columns and which of them are brows, and the report's lines about them.
struct EvaluationInputs {
  retarget::Sequence source;
  Eigen::MatrixXd truth;
  std::vector<std::string> outputs;
  std::vector<int> brow_outputs;
  std::vector<std::string> setup_lines, notes;
  std::unique_ptr<rig::MeshProtocol> mesh;  // the mesh protocol only
  // The rig that the truth's and the methods' columns pose (the character; none when unknown).
  std::unique_ptr<rig::Rig> rig;
};

// --truth: the truth track gives the labels and the reference for every frame.
EvaluationInputs parameter_protocol(const EvalOptions& o, const GlobalOptions& global);
// --actor/--character: the truth is the rig-space solve of the transferred actor mesh.
EvaluationInputs mesh_protocol(const EvalOptions& o, const GlobalOptions& global);

}  // namespace pipeline
