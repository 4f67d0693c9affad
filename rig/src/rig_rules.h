#pragma once
// The one description of a rig's evaluation rules (rig.h, the evaluation order), shared by the
// Evaluator and the rig-space solve:
//   - a parameter is clamped to its range (NaN becomes the clamped 0);
//   - each drive adds its driven-key curve of its control's value to its shape's weight (a rig
//     without controls: each parameter is its shape's weight);
//   - a combination shape's weight is the product of its inputs' weights (inputs first);
//   - a joint rotates by the product of its rotations, each by its curve's degrees of its driver.
// Each rule gives its value and, on request, its derivative by the parameters; a curve's slope is
// taken on a chosen side of the value (the curves are piecewise linear). The Evaluator asks for
// values only; the solve asks for the Jacobian. Blending vertices (float in the Evaluator, double
// in the solve) stays with each.

#include <Eigen/Core>
#include <utility>
#include <vector>

#include "rig/rig.h"

namespace rig {

// Slope of a piecewise-linear curve at `v` on the given side (+1: the segment to the right of v,
// -1: to the left). Zero beyond the ends, where the curve is constant.
double curve_slope(const Curve& curve, double v, int side);

class RuleSet {
 public:
  // Resolves the rig's names once; the rig must be index()ed and outlive the rule set.
  explicit RuleSet(const Rig& rig);

  int parameters() const { return parameters_; }
  int shapes() const { return shapes_; }

  // Parameter q's value clamped to its range; NaN is taken as 0 (then clamped).
  double clamp(int parameter, double value) const;

  // The weight of every shape (#S, rig.shapes order) at clamped parameters `p`, into `weights`
  // (sized #S). With `derivatives` (#S x #P, sized by the call), also d weights / d p, the slope
  // of each curve taken on side[q] of p[q].
  void shape_weights(const Eigen::VectorXd& p, Eigen::VectorXd& weights,
                     const std::vector<int>* side = nullptr,
                     Eigen::MatrixXd* derivatives = nullptr) const;

  // Joint `joint`'s rotation at clamped parameters `p`: the product of its rotations in order,
  // those at zero degrees left out. `moved` says whether any angle is non-zero. With
  // `derivatives`, also (parameter, d R / d parameter) for each rotation whose curve has a
  // non-zero slope on side[parameter].
  Eigen::Matrix3d joint_rotation(
      size_t joint, const Eigen::VectorXd& p, bool& moved, const std::vector<int>* side = nullptr,
      std::vector<std::pair<int, Eigen::Matrix3d>>* derivatives = nullptr) const;

  // Per parameter: the x of every curve it feeds (drives and joint rotations), unsorted.
  const std::vector<std::vector<double>>& curve_points() const { return curve_points_; }

 private:
  struct Feed {
    int shape;
    int parameter;
    const Curve* curve;  // null: the parameter is the weight
  };
  const Rig& rig_;
  int parameters_ = 0;
  int shapes_ = 0;
  std::vector<Feed> feeds_;                           // controls' drives in order
  std::vector<std::vector<int>> combination_inputs_;  // per entry of rig.combination_order
  std::vector<std::vector<int>> rotation_driver_;     // per joint, per rotation
  std::vector<std::vector<double>> curve_points_;
};

}  // namespace rig
