#pragma once
// Poses a rig: parameters in, mesh with vertex normals out (see rig.h for the evaluation order).

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "rig/mesh.h"
#include "rig/rig.h"

namespace rig {

class RuleSet;  // the evaluation rules, shared with the rig-space solve (src/rig_rules.h)

// A parameter that was outside its range and was clamped. Reported once per parameter: the
// first offending value and evaluation; count says how many evaluations clamped it.
struct ClampReport {
  std::string parameter;
  double value = 0.0;  // the first value found outside [min, max]
  double min = 0.0;
  double max = 0.0;
  int64_t evaluation = 0;  // 0-based index of the evaluate() call that first clamped it
  int64_t count = 0;       // evaluations that clamped it so far
};

class Evaluator {
 public:
  // Keeps a reference to `rig`: the rig must outlive the evaluator. The rig must be index()ed.
  explicit Evaluator(const Rig& rig);

  // params: #P, in rig.parameter_names() order (clamped to the ranges). Returns the posed mesh
  // (positions, vertex and face normals; topology and materials as the neutral's), owned by the
  // evaluator and overwritten by the next call. Allocates nothing.
  const Mesh& evaluate(const Eigen::VectorXd& params);
  // Same as evaluate() but every shape, vertex by vertex, with dense deltas (the baseline the
  // benchmark compares against). Builds the dense table on first use.
  const Mesh& evaluate_dense(const Eigen::VectorXd& params);

  // The shape weights of the last evaluation (#S, rig.shapes order, combinations included).
  const Eigen::VectorXd& shape_weights() const { return weights_; }
  // The clamped parameters of the last evaluation.
  const Eigen::VectorXd& clamped_parameters() const { return clamped_; }
  const std::vector<ClampReport>& clamp_reports() const { return reports_; }
  const Mesh& mesh() const { return mesh_; }

 private:
  void compute_weights(const Eigen::VectorXd& params);
  void apply_joints();
  void compute_normals();

  const Rig& rig_;
  Mesh mesh_;
  std::vector<std::array<uint32_t, 3>> triangles_;
  std::vector<float> neutral_xyz_;  // #V*3
  std::vector<double> delta_xyz_;   // #V*3: sum of weighted deltas, added to the neutral last
  void add_neutral();
  Eigen::VectorXd clamped_;
  Eigen::VectorXd weights_;
  std::vector<int> report_index_;  // per parameter: index into reports_ or -1
  std::vector<ClampReport> reports_;
  int64_t evaluations_ = 0;
  std::vector<float> dense_;  // #S * #V * 3, built by evaluate_dense
  // Clamping, shape weights and joint rotations (names resolved once).
  std::shared_ptr<const RuleSet> rules_;
};

}  // namespace rig
