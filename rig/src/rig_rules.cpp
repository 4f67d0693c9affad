#include "rig_rules.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace rig {

double curve_slope(const Curve& curve, double v, int side) {
  const size_t n = curve.x.size();
  if (n < 2) return 0.0;
  // The segment [x[i], x[i+1]] that the side of v falls in.
  size_t hi;
  if (side > 0) {
    hi = static_cast<size_t>(std::upper_bound(curve.x.begin(), curve.x.end(), v) - curve.x.begin());
  } else {
    hi = static_cast<size_t>(std::lower_bound(curve.x.begin(), curve.x.end(), v) - curve.x.begin());
  }
  if (hi == 0 || hi >= n) return 0.0;
  return (curve.y[hi] - curve.y[hi - 1]) / (curve.x[hi] - curve.x[hi - 1]);
}

RuleSet::RuleSet(const Rig& rig) : rig_(rig) {
  parameters_ = static_cast<int>(rig.parameter_names().size());
  shapes_ = static_cast<int>(rig.shapes.size());
  curve_points_.resize(static_cast<size_t>(parameters_));
  if (!rig.controls.empty()) {
    for (size_t c = 0; c < rig.controls.size(); ++c)
      for (const Drive& d : rig.controls[c].drives) {
        feeds_.push_back({rig.shape_index(d.shape), static_cast<int>(c), &d.curve});
        auto& points = curve_points_[c];
        points.insert(points.end(), d.curve.x.begin(), d.curve.x.end());
      }
  } else {
    int p = 0;
    for (size_t s = 0; s < rig.shapes.size(); ++s)
      if (rig.shapes[s].combination.empty()) feeds_.push_back({static_cast<int>(s), p++, nullptr});
  }
  for (int s : rig.combination_order) {
    std::vector<int> inputs;
    for (const std::string& name : rig.shapes[static_cast<size_t>(s)].combination)
      inputs.push_back(rig.shape_index(name));
    combination_inputs_.push_back(inputs);
  }
  for (const Joint& joint : rig.joints) {
    std::vector<int> drivers;
    for (const JointRotation& rotation : joint.rotations) {
      drivers.push_back(rig.parameter_index(rotation.driver));
      auto& points = curve_points_[static_cast<size_t>(drivers.back())];
      points.insert(points.end(), rotation.degrees.x.begin(), rotation.degrees.x.end());
    }
    rotation_driver_.push_back(drivers);
  }
}

double RuleSet::clamp(int parameter, double value) const {
  const size_t q = static_cast<size_t>(parameter);
  const double lo = rig_.parameter_min()[q], hi = rig_.parameter_max()[q];
  return std::isnan(value) ? std::clamp(0.0, lo, hi) : std::clamp(value, lo, hi);
}

void RuleSet::shape_weights(const Eigen::VectorXd& p, Eigen::VectorXd& weights,
                            const std::vector<int>* side, Eigen::MatrixXd* derivatives) const {
  weights.setZero();
  if (derivatives) derivatives->setZero(shapes_, parameters_);
  for (const Feed& f : feeds_) {
    const double v = p[f.parameter];
    if (f.curve) {
      weights[f.shape] += (*f.curve)(v);
      if (derivatives)
        (*derivatives)(f.shape, f.parameter) +=
            curve_slope(*f.curve, v, (*side)[static_cast<size_t>(f.parameter)]);
    } else {
      weights[f.shape] += v;
      if (derivatives) (*derivatives)(f.shape, f.parameter) += 1.0;
    }
  }
  for (size_t k = 0; k < rig_.combination_order.size(); ++k) {
    const std::vector<int>& inputs = combination_inputs_[k];
    const int s = rig_.combination_order[k];
    double product = 1.0;
    for (int i : inputs) product *= weights[i];
    weights[s] = product;
    if (derivatives) {
      Eigen::MatrixXd& dw = *derivatives;
      dw.row(s).setZero();
      for (size_t i = 0; i < inputs.size(); ++i) {
        double others = 1.0;
        for (size_t j = 0; j < inputs.size(); ++j)
          if (j != i) others *= weights[inputs[j]];
        dw.row(s) += others * dw.row(inputs[i]);
      }
    }
  }
}

Eigen::Matrix3d RuleSet::joint_rotation(
    size_t joint, const Eigen::VectorXd& p, bool& moved, const std::vector<int>* side,
    std::vector<std::pair<int, Eigen::Matrix3d>>* derivatives) const {
  const Joint& j = rig_.joints[joint];
  const std::vector<int>& drivers = rotation_driver_[joint];
  const size_t n = j.rotations.size();
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  moved = false;
  for (size_t r = 0; r < n; ++r) {
    const double degrees = j.rotations[r].degrees(p[drivers[r]]);
    if (degrees == 0.0) continue;
    R = R * Eigen::AngleAxisd(degrees * M_PI / 180.0, j.rotations[r].axis.normalized())
                .toRotationMatrix();
    moved = true;
  }
  if (!derivatives) return R;
  derivatives->clear();
  // d(R_0 ... R_n-1)/dp through R_r = exp(angle_r K_r): R_0 ... R_r-1 K_r R_r ... R_n-1 times
  // d angle_r / dp.
  std::vector<Eigen::Matrix3d> factors(n);
  for (size_t r = 0; r < n; ++r) {
    const double degrees = j.rotations[r].degrees(p[drivers[r]]);
    factors[r] = degrees == 0.0
                     ? Eigen::Matrix3d::Identity()
                     : Eigen::AngleAxisd(degrees * M_PI / 180.0, j.rotations[r].axis.normalized())
                           .toRotationMatrix();
  }
  for (size_t r = 0; r < n; ++r) {
    const int q = drivers[r];
    const double slope =
        curve_slope(j.rotations[r].degrees, p[q], (*side)[static_cast<size_t>(q)]) * (M_PI / 180.0);
    if (slope == 0.0) continue;
    const Eigen::Vector3d axis = j.rotations[r].axis.normalized();
    Eigen::Matrix3d K;
    K << 0, -axis.z(), axis.y(), axis.z(), 0, -axis.x(), -axis.y(), axis.x(), 0;
    Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
    for (size_t i = 0; i < r; ++i) D = D * factors[i];
    D = D * K * factors[r];
    for (size_t i = r + 1; i < n; ++i) D = D * factors[i];
    derivatives->push_back({q, slope * D});
  }
  return R;
}

}  // namespace rig
