#pragma once
// The rig-space solve: which control values, within their ranges, pose the rig closest to a
// target mesh of the same topology? And the mesh ground truth of `rigmap eval`: an actor's
// expression transferred onto a character of the same topology.
//
//   rig::SolveResult s = rig::solve_rig(rig, target_positions);     // target: #V x 3
//   s.parameters;                                                    // #P, within the ranges
//
// The objective is E(p) = sum over the rig's active vertices of |x_v(p) - target_v|^2
// (x(p) = the evaluation of rig.h in double precision), plus, for a sequence, a smoothness term
// lambda * sum_t |p_t - p_{t-1}|^2. Vertices that no shape and no joint moves are left out (they
// add a constant to E). The method is projected Gauss-Newton on the exact Jacobian: each driven-key
// curve is piecewise linear, so on each "piece" (the box between consecutive breakpoints of every
// curve a parameter drives) a rig without combination shapes or joints is linear in its
// parameters and one box-constrained least-squares step (an active-set solve of the bounded
// normal equations) lands on the piece's optimum; at a breakpoint the side along which E
// decreases is taken. Combination shapes (products) and joints (rotations) make x(p) nonlinear:
// their exact derivatives enter the same Jacobian and a backtracking line search keeps E
// decreasing. The answer is a local minimum, started from `initial` (or the defaults).
//
// Precision: the evaluation here is in double precision, so a mesh posed by this rig in double
// is recovered to ~1e-10; a mesh posed by rig::Evaluator (float positions) to about
// float epsilon x mesh size / delta size (1e-6 for a centimetre-scale face).

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "rig/mesh.h"
#include "rig/rig.h"

namespace rig {

struct SolveOptions {
  int max_iterations = 50;        // Gauss-Newton iterations per frame (per sweep for a sequence)
  double step_tolerance = 1e-12;  // stop when max |step| of an iteration is below this
  double smoothness = 0.0;        // lambda of the sequence term (solve_rig_sequence), >= 0
  int sweeps = 4;                 // Gauss-Seidel sweeps over the frames when smoothness > 0
};

struct SolveResult {
  Eigen::VectorXd parameters;  // #P in rig.parameter_names() order, each within its range
  double residual_rms = 0.0;   // sqrt(mean over active vertices of |x_v - target_v|^2), mesh units
  double residual_max = 0.0;   // max over all vertices of |x_v - target_v| (mesh units)
  int iterations = 0;
};

// Positions of `rig` posed by `params` (#P, clamped to the ranges), evaluated in double
// precision in the order of rig.h. Returns #V x 3. The rig must be index()ed.
Eigen::MatrixXd pose_positions(const Rig& rig, const Eigen::VectorXd& params);

// #V x 3 positions of a mesh (double).
Eigen::MatrixXd mesh_positions(const Mesh& mesh);

// Indices of the vertices that some shape or joint of `rig` moves (ascending): the face region
// the solve fits and `rigmap eval` measures vertex errors on.
std::vector<int> active_vertices(const Rig& rig);

// One target (#V x 3, the rig's topology). initial: #P start values (empty = the defaults).
// Throws rig::InputError (file rig.source) when the vertex count differs or a value is not finite.
SolveResult solve_rig(const Rig& rig, const Eigen::MatrixXd& target,
                      const SolveOptions& options = {}, const Eigen::VectorXd& initial = {});

// A sequence of targets (each #V x 3): frame t starts from frame t-1's answer. With
// options.smoothness > 0 the frames are coupled by lambda |p_t - p_{t-1}|^2 and solved by
// options.sweeps Gauss-Seidel sweeps (each frame re-solved with its neighbours held).
// progress, when given, is called with the number of frames done (first sweep).
// Returns T x #P.
Eigen::MatrixXd solve_rig_sequence(const Rig& rig, const std::vector<Eigen::MatrixXd>& targets,
                                   const SolveOptions& options = {},
                                   std::vector<SolveResult>* results = nullptr,
                                   const std::function<void(int)>& progress = {});

// The same, resolved once for many calls on one rig (the free functions build one each time).
// Keeps a reference to `rig`, which must outlive it.
class RigSolver {
 public:
  explicit RigSolver(const Rig& rig);
  ~RigSolver();
  RigSolver(const RigSolver&) = delete;
  RigSolver& operator=(const RigSolver&) = delete;

  SolveResult solve(const Eigen::MatrixXd& target, const SolveOptions& options = {},
                    const Eigen::VectorXd& initial = {}) const;
  // #A x 3 positions of active_vertices() posed by params (#P, clamped), double precision.
  Eigen::MatrixXd pose_active(const Eigen::VectorXd& params) const;
  // #V x 3, as pose_positions().
  Eigen::MatrixXd pose(const Eigen::VectorXd& params) const;
  const std::vector<int>& active() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The mesh ground truth (deformation transfer on a shared topology): the character's true
// positions when the actor is posed as actor_posed, i.e.
//   character_neutral + (actor_posed - actor_neutral)      (all #V x 3).
// Throws rig::InputError when the shapes differ.
Eigen::MatrixXd transfer_expression(const Eigen::MatrixXd& actor_neutral,
                                    const Eigen::MatrixXd& actor_posed,
                                    const Eigen::MatrixXd& character_neutral);

}  // namespace rig
