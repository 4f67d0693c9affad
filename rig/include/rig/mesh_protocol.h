#pragma once
// The mesh evaluation protocol of `rigmap eval` (the parameter protocol is retarget/evaluation.h):
// how well do predicted character controls reproduce the character's true mesh?
//
//   - The source drives the actor: actor_parameters() binds its channels to the actor's
//     parameters by canonical name (undriven parameters stay at their defaults).
//   - The character's true mesh at each frame is the actor's displacement from its neutral added
//     to the character's neutral (transfer_expression, rig/solve.h); both rigs share a topology.
//   - Its true controls are the rig-space solve of that mesh (RigSolver), each frame started from
//     the previous frame's answer.
//   - Vertex errors compare the character posed by predicted controls with the true mesh over
//     the character's face region (active_vertices), in millimetres.
//   - The fit floor is the vertex error of the true controls themselves: how far the
//     character's best pose is from the true mesh, a bound no method can beat.
//
//   rig::MeshProtocol protocol(actor, character, rig::actor_parameters(actor, source, name),
//                              source.valid, options);
//   protocol.truth();                           // N x #P: the labels and reference
//   protocol.vertex_errors(predicted, rows);    // {mean, max} mm over the stored frames of rows

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "rig/rig.h"
#include "rig/solve.h"
#include "sequence/sequence.h"

namespace rig {

struct MeshProtocolOptions {
  int vertex_every = 1;   // keep the true mesh of every k-th (valid) frame for vertex errors
  double unit_mm = 10.0;  // millimetres per mesh unit (ICT-FaceKit and the built-in faces: cm)
  std::function<void(int frames_done)> progress;  // called after each frame's solve
  SolveOptions solve;                             // the rig-space solve of each frame (rig/solve.h)
};

struct VertexErrors {
  double mean_mm = 0.0;
  double max_mm = 0.0;
};

// N x #P of the actor: each of its parameters that a channel of `source` names (by canonical
// name) takes that channel, the others their defaults. Throws InputError naming `source_name`
// when no channel names a parameter of the actor.
Eigen::MatrixXd actor_parameters(const Rig& actor, const retarget::Sequence& source,
                                 const std::string& source_name, int* bound_parameters = nullptr);

// The character's parameters whose cross-talk counts as brow movement: controls of group
// "brows" or with "brow" in their canonical name (a rig without controls: shapes named so).
std::vector<int> brow_parameters(const Rig& character);

class MeshProtocol {
 public:
  // actor_parameters: N x #P of the actor; valid: N flags (empty = every frame valid; vertex
  // errors are measured on valid frames only). Throws InputError (file character.source) when
  // the two rigs' vertex counts differ. Keeps a copy of the character.
  MeshProtocol(const Rig& actor, const Rig& character, const Eigen::MatrixXd& actor_parameters,
               const std::vector<uint8_t>& valid, const MeshProtocolOptions& options = {});
  ~MeshProtocol();
  MeshProtocol(const MeshProtocol&) = delete;
  MeshProtocol& operator=(const MeshProtocol&) = delete;

  // N x #P of the character: the solved true controls of every frame.
  const Eigen::MatrixXd& truth() const;
  // predicted: N x #P of the character. Over the frames of `rows` whose true mesh is stored.
  VertexErrors vertex_errors(const Eigen::MatrixXd& predicted, const std::vector<int>& rows) const;
  // vertex_errors() of truth() over every stored frame.
  VertexErrors fit_floor() const;
  // Frames with a stored true mesh, and the face-region vertices measured on each.
  int scored_frames() const;
  int scored_vertices() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rig
