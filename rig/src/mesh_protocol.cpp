#include "rig/mesh_protocol.h"

#include <algorithm>

#include "rig/bind.h"
#include "rig/error.h"
#include "rig/solve.h"
#include "sequence/channel_names.h"

namespace rig {

Eigen::MatrixXd actor_parameters(const Rig& actor, const retarget::Sequence& source,
                                 const std::string& source_name, int* bound_parameters) {
  BoundTrack bound = bind_track(source, actor, source_name);
  if (bound_parameters) *bound_parameters = bound.num_bound();
  return std::move(bound.parameters);
}

std::vector<int> brow_parameters(const Rig& character) {
  std::vector<int> brows;
  if (!character.controls.empty()) {
    for (size_t i = 0; i < character.controls.size(); ++i) {
      const Control& control = character.controls[i];
      if (control.group == "brows" ||
          retarget::canonical_channel_name(control.name).find("brow") != std::string::npos) {
        brows.push_back(static_cast<int>(i));
      }
    }
    return brows;
  }
  const std::vector<std::string>& names = character.parameter_names();
  for (size_t i = 0; i < names.size(); ++i) {
    if (retarget::canonical_channel_name(names[i]).find("brow") != std::string::npos) {
      brows.push_back(static_cast<int>(i));
    }
  }
  return brows;
}

struct MeshProtocol::Impl {
  Rig character;
  std::unique_ptr<RigSolver> solver;
  MeshProtocolOptions options;
  Eigen::MatrixXd truth;
  std::vector<int> slot;                     // per frame: index into true_meshes, or -1
  std::vector<int> stored_rows;              // frames with a stored true mesh
  std::vector<Eigen::MatrixXf> true_meshes;  // #A x 3 true positions of the active vertices

  // Sum and max of the vertex distances of `predicted` row `row` to its stored true mesh.
  void add_errors(const Eigen::VectorXd& parameters, int stored, double& sum, double& worst,
                  long& count) const {
    const Eigen::MatrixXd posed = solver->pose_active(parameters);
    const Eigen::VectorXd distance =
        (posed - true_meshes[static_cast<size_t>(stored)].cast<double>()).rowwise().norm();
    sum += distance.sum();
    count += distance.size();
    worst = std::max(worst, distance.maxCoeff());
  }
  VertexErrors in_mm(double sum, double worst, long count) const {
    return {count ? sum / static_cast<double>(count) * options.unit_mm : 0.0,
            worst * options.unit_mm};
  }
};

MeshProtocol::MeshProtocol(const Rig& actor, const Rig& character,
                           const Eigen::MatrixXd& actor_parameters,
                           const std::vector<uint8_t>& valid, const MeshProtocolOptions& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.character = character;
  m.options = options;
  const size_t actor_vertices = actor.neutral().trimesh.n_vertices();
  const size_t character_vertices = character.neutral().trimesh.n_vertices();
  if (actor_vertices != character_vertices) {
    throw InputError(character.source, 0, 0,
                     "has " + std::to_string(character_vertices) + " vertices and the actor " +
                         actor.source + " " + std::to_string(actor_vertices) +
                         ": the mesh protocol needs one topology");
  }
  RigSolver actor_pose(actor);
  m.solver = std::make_unique<RigSolver>(m.character);
  const Eigen::MatrixXd actor_neutral = mesh_positions(actor.neutral());
  const Eigen::MatrixXd character_neutral = mesh_positions(m.character.neutral());
  const std::vector<int>& active = m.solver->active();
  const int frames = static_cast<int>(actor_parameters.rows());
  const int every = std::max(1, options.vertex_every);
  m.truth.resize(frames, static_cast<Eigen::Index>(m.character.parameter_names().size()));
  m.slot.assign(static_cast<size_t>(frames), -1);
  const SolveOptions& solve_options = options.solve;
  Eigen::VectorXd start = m.character.default_parameters();
  for (int r = 0; r < frames; ++r) {
    const Eigen::MatrixXd target = transfer_expression(
        actor_neutral, actor_pose.pose(actor_parameters.row(r).transpose()), character_neutral);
    const SolveResult solved = m.solver->solve(target, solve_options, start);
    start = solved.parameters;
    m.truth.row(r) = solved.parameters.transpose();
    const bool is_valid = valid.empty() || valid[static_cast<size_t>(r)] != 0;
    if (is_valid && r % every == 0) {
      Eigen::MatrixXf true_mesh(static_cast<Eigen::Index>(active.size()), 3);
      for (size_t k = 0; k < active.size(); ++k) {
        true_mesh.row(static_cast<Eigen::Index>(k)) = target.row(active[k]).cast<float>();
      }
      m.slot[static_cast<size_t>(r)] = static_cast<int>(m.true_meshes.size());
      m.true_meshes.push_back(std::move(true_mesh));
      m.stored_rows.push_back(r);
    }
    if (options.progress) options.progress(r + 1);
  }
}

MeshProtocol::~MeshProtocol() = default;

const Eigen::MatrixXd& MeshProtocol::truth() const { return impl_->truth; }

VertexErrors MeshProtocol::vertex_errors(const Eigen::MatrixXd& predicted,
                                         const std::vector<int>& rows) const {
  double sum = 0.0, worst = 0.0;
  long count = 0;
  for (int r : rows) {
    const int stored = impl_->slot[static_cast<size_t>(r)];
    if (stored >= 0) impl_->add_errors(predicted.row(r).transpose(), stored, sum, worst, count);
  }
  return impl_->in_mm(sum, worst, count);
}

VertexErrors MeshProtocol::fit_floor() const {
  return vertex_errors(impl_->truth, impl_->stored_rows);
}

int MeshProtocol::scored_frames() const { return static_cast<int>(impl_->stored_rows.size()); }

int MeshProtocol::scored_vertices() const {
  return static_cast<int>(impl_->solver->active().size());
}

}  // namespace rig
