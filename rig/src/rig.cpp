#include "rig/rig.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <unordered_map>

#include "rig/error.h"

namespace rig {

double Curve::operator()(double value) const {
  const size_t n = x.size();
  if (n == 0) return 0.0;
  if (n == 1 || value <= x.front()) return y.front();
  if (value >= x.back()) return y.back();
  const size_t hi = static_cast<size_t>(std::upper_bound(x.begin(), x.end(), value) - x.begin());
  const size_t lo = hi - 1;
  const double t = (value - x[lo]) / (x[hi] - x[lo]);
  return y[lo] + t * (y[hi] - y[lo]);
}

int Rig::parameter_index(const std::string& n) const {
  for (size_t i = 0; i < parameter_names_.size(); ++i)
    if (parameter_names_[i] == n) return static_cast<int>(i);
  return -1;
}

int Rig::shape_index(const std::string& n) const {
  for (size_t i = 0; i < shapes.size(); ++i)
    if (shapes[i].name == n) return static_cast<int>(i);
  return -1;
}

Eigen::VectorXd Rig::default_parameters() const {
  Eigen::VectorXd p(static_cast<Eigen::Index>(parameter_default_.size()));
  for (size_t i = 0; i < parameter_default_.size(); ++i)
    p[static_cast<Eigen::Index>(i)] = parameter_default_[i];
  return p;
}

namespace {

void check_curve(const Curve& c, const std::string& src, const std::string& key) {
  if (c.x.empty() || c.x.size() != c.y.size())
    throw InputError(src, key, "a curve needs at least one [input, output] key");
  for (size_t i = 0; i < c.x.size(); ++i) {
    if (!std::isfinite(c.x[i]) || !std::isfinite(c.y[i]))
      throw InputError(src, key + "[" + std::to_string(i) + "]", "key is not a finite number");
    if (i > 0 && !(c.x[i] > c.x[i - 1]))
      throw InputError(src, key + "[" + std::to_string(i) + "]",
                       "key inputs must increase strictly, found " + std::to_string(c.x[i]) +
                           " after " + std::to_string(c.x[i - 1]));
  }
}

}  // namespace

void Rig::index() {
  const std::string& src = source;
  const size_t nv = neutral_mesh.trimesh.n_vertices();
  if (nv == 0) throw InputError(src, "neutral", "the neutral mesh has no vertices");
  if (neutral_mesh.materials.empty()) neutral_mesh.materials.push_back(Material{"default"});
  if (neutral_mesh.face_material.size() != neutral_mesh.trimesh.n_faces())
    neutral_mesh.face_material.assign(neutral_mesh.trimesh.n_faces(), 0);
  for (size_t f = 0; f < neutral_mesh.face_material.size(); ++f)
    if (neutral_mesh.face_material[f] >= neutral_mesh.materials.size())
      throw InputError(src, "neutral",
                       "face " + std::to_string(f) + " has material index " +
                           std::to_string(neutral_mesh.face_material[f]) + " but there are " +
                           std::to_string(neutral_mesh.materials.size()));

  std::unordered_map<std::string, int> shape_of;
  for (size_t s = 0; s < shapes.size(); ++s) {
    const Blendshape& b = shapes[s];
    const std::string key = "shapes[" + std::to_string(s) + "]";
    if (b.name.empty()) throw InputError(src, key + ".name", "a shape needs a name");
    if (!shape_of.emplace(b.name, static_cast<int>(s)).second)
      throw InputError(src, key + ".name", "duplicate shape name '" + b.name + "'");
    if (b.vertices.size() != b.deltas.size())
      throw InputError(src, key, "vertex and delta counts differ");
    for (uint32_t v : b.vertices)
      if (v >= nv)
        throw InputError(src, key,
                         "shape '" + b.name + "' moves vertex " + std::to_string(v) +
                             " but the neutral has " + std::to_string(nv));
    if (!(b.min <= b.max)) throw InputError(src, key, "min must not exceed max");
  }
  // Combination shapes: known inputs, topological order, no cycles.
  combination_order.clear();
  std::vector<int> state(shapes.size(), 0);  // 0 new, 1 visiting, 2 done
  std::function<void(int, const std::string&)> visit = [&](int s, const std::string& key) {
    if (state[s] == 2) return;
    if (state[s] == 1)
      throw InputError(src, key, "cycle in combination shapes through '" + shapes[s].name + "'");
    state[s] = 1;
    const Blendshape& b = shapes[s];
    for (size_t i = 0; i < b.combination.size(); ++i) {
      const std::string k =
          "shapes[" + std::to_string(s) + "].combination[" + std::to_string(i) + "]";
      auto it = shape_of.find(b.combination[i]);
      if (it == shape_of.end())
        throw InputError(src, k, "unknown shape '" + b.combination[i] + "'");
      visit(it->second, k);
    }
    state[s] = 2;
    if (!b.combination.empty()) combination_order.push_back(s);
  };
  for (size_t s = 0; s < shapes.size(); ++s)
    visit(static_cast<int>(s), "shapes[" + std::to_string(s) + "]");

  parameter_names_.clear();
  parameter_min_.clear();
  parameter_max_.clear();
  parameter_default_.clear();
  if (!controls.empty()) {
    std::unordered_map<std::string, int> control_of;
    for (size_t c = 0; c < controls.size(); ++c) {
      const Control& ctl = controls[c];
      const std::string key = "controls[" + std::to_string(c) + "]";
      if (ctl.name.empty()) throw InputError(src, key + ".name", "a control needs a name");
      if (!control_of.emplace(ctl.name, static_cast<int>(c)).second)
        throw InputError(src, key + ".name", "duplicate control name '" + ctl.name + "'");
      if (!(ctl.min <= ctl.max) || !std::isfinite(ctl.min) || !std::isfinite(ctl.max))
        throw InputError(src, key, "range needs finite min <= max");
      if (ctl.default_value < ctl.min || ctl.default_value > ctl.max)
        throw InputError(src, key + ".default", "default outside [min, max]");
      for (size_t d = 0; d < ctl.drives.size(); ++d) {
        const std::string dk = key + ".drives[" + std::to_string(d) + "]";
        auto it = shape_of.find(ctl.drives[d].shape);
        if (it == shape_of.end())
          throw InputError(src, dk + ".shape", "unknown shape '" + ctl.drives[d].shape + "'");
        if (!shapes[it->second].combination.empty())
          throw InputError(src, dk + ".shape",
                           "shape '" + ctl.drives[d].shape +
                               "' is a combination shape; its weight comes from its inputs");
        check_curve(ctl.drives[d].curve, src, dk + ".keys");
      }
      parameter_names_.push_back(ctl.name);
      parameter_min_.push_back(ctl.min);
      parameter_max_.push_back(ctl.max);
      parameter_default_.push_back(ctl.default_value);
    }
  } else {
    for (const Blendshape& b : shapes) {
      if (!b.combination.empty()) continue;
      parameter_names_.push_back(b.name);
      parameter_min_.push_back(b.min);
      parameter_max_.push_back(b.max);
      parameter_default_.push_back(std::clamp(b.default_weight, b.min, b.max));
    }
  }
  std::unordered_map<std::string, int> joint_of;
  for (size_t j = 0; j < joints.size(); ++j) {
    const Joint& jt = joints[j];
    const std::string key = "joints[" + std::to_string(j) + "]";
    if (jt.name.empty()) throw InputError(src, key + ".name", "a joint needs a name");
    if (!joint_of.emplace(jt.name, static_cast<int>(j)).second)
      throw InputError(src, key + ".name", "duplicate joint name '" + jt.name + "'");
    if (jt.vertices.size() != jt.weights.size())
      throw InputError(src, key, "vertex and weight counts differ");
    for (uint32_t v : jt.vertices)
      if (v >= nv)
        throw InputError(src, key + ".vertices",
                         "vertex " + std::to_string(v) + " out of range (the neutral has " +
                             std::to_string(nv) + ")");
    for (size_t r = 0; r < jt.rotations.size(); ++r) {
      const JointRotation& rot = jt.rotations[r];
      const std::string rk = key + ".rotations[" + std::to_string(r) + "]";
      if (parameter_index(rot.driver) < 0)
        throw InputError(
            src, rk + ".driver",
            "unknown parameter '" + rot.driver + "'" +
                (controls.empty() ? " (no shape of that name)" : " (no control of that name)"));
      if (!(rot.axis.norm() > 1e-12) || !rot.axis.allFinite())
        throw InputError(src, rk + ".axis", "axis must be a non-zero vector");
      check_curve(rot.degrees, src, rk + ".keys");
    }
  }
}

}  // namespace rig
