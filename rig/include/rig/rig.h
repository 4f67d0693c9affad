#pragma once
// A character's rig: a neutral mesh, sparse blendshape deltas, controls with driven-key curves,
// combination (corrective) shapes and joints for rigid parts. (Contract shared with render/ and
// cli/.)
//
// The evaluation order (rig::Evaluator) is:
//   1. each parameter is clamped to its range (controls: [min, max]; a rig without controls is
//      driven by its blendshape weights directly, each clamped to the shape's [min, max]);
//   2. shape weights: w[s] = sum over the controls' drives of curve(control value) (or the
//      parameter itself when the rig has no controls); a combination shape's weight is the
//      product of its inputs' weights (inputs may be combinations themselves; no cycles);
//   3. positions = neutral + sum_s w[s] * delta[s] (sparse deltas);
//   4. joints in their order: p <- p + weight(v) * (R (p - pivot) + pivot - p), R the product of
//      the joint's rotations, each an angle (degrees) that a curve of one parameter gives;
//   5. area-weighted vertex normals (and face normals).

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "rig/mesh.h"

namespace rig {

// A piecewise-linear curve through (x[i], y[i]), x strictly increasing, constant beyond the ends
// (Maya's set-driven keys with linear tangents). One key gives a constant.
struct Curve {
  std::vector<double> x;
  std::vector<double> y;
  double operator()(double value) const;
  static Curve linear(double x0, double y0, double x1, double y1) { return {{x0, x1}, {y0, y1}}; }
};

struct Blendshape {
  std::string name;
  // Sparse deltas: vertices[k] moves by deltas[k] (mesh units) at weight 1. Only vertices that
  // move more than the load tolerance are kept.
  std::vector<uint32_t> vertices;
  std::vector<Eigen::Vector3f> deltas;
  // Non-empty: a combination (corrective) shape whose weight is the product of these shapes'
  // weights. It is not a parameter and no control drives it.
  std::vector<std::string> combination;
  // Range and default when the rig has no controls (the weight is then a parameter).
  double min = 0.0;
  double max = 1.0;
  double default_weight = 0.0;
};

// A control drives one shape through a curve of the control's value.
struct Drive {
  std::string shape;
  Curve curve;
};

// What an animator touches: a slider (or one axis of a 2-D handle).
struct Control {
  std::string name;
  std::string group;  // "mouth", "brows", "eyes", ... (for listing and UIs)
  double min = 0.0;
  double max = 1.0;
  double default_value = 0.0;
  std::vector<Drive> drives;
};

// One rotation of a joint: angle_degrees = curve(value of the parameter named driver), about
// axis (unit) through the joint's pivot.
struct JointRotation {
  Eigen::Vector3d axis{0.0, 1.0, 0.0};
  std::string driver;
  Curve degrees;
};

// A rigid part moved by linear blend skinning: vertices[k] follows the joint with weights[k].
struct Joint {
  std::string name;
  Eigen::Vector3d pivot = Eigen::Vector3d::Zero();
  std::vector<JointRotation> rotations;  // applied as R = R_0 * R_1 * ... (R_last first)
  std::vector<uint32_t> vertices;
  std::vector<float> weights;
};

// A rig is a value: copy it, keep it, evaluate it with any number of Evaluators.
// Fill the public fields and call index() (the loaders and built-ins do) before using
// parameter_names() or an Evaluator; index() validates references and throws rig::InputError.
struct Rig {
  std::string name;
  std::string source;  // the file (or "builtin:...") it was loaded from, for messages
  Mesh neutral_mesh;
  std::vector<Blendshape> shapes;
  std::vector<Control> controls;
  std::vector<Joint> joints;

  // The controls' names in order, or (no controls) the non-combination shapes' names in order.
  const std::vector<std::string>& parameter_names() const { return parameter_names_; }
  const Mesh& neutral() const { return neutral_mesh; }
  // Index of a parameter by exact name, or -1.
  int parameter_index(const std::string& name) const;
  // Index of a shape by exact name, or -1.
  int shape_index(const std::string& name) const;
  // Each parameter's range and default, in parameter_names() order.
  const std::vector<double>& parameter_min() const { return parameter_min_; }
  const std::vector<double>& parameter_max() const { return parameter_max_; }
  Eigen::VectorXd default_parameters() const;

  // Validates (unique names, known shapes and drivers, no combination cycles, vertex indices in
  // range, curves increasing) and builds the lookup tables. Throws InputError naming
  // `source` and the key (e.g. "controls[2].drives[0].shape").
  void index();

  // Filled by index(): evaluation order of the combination shapes (inputs before users).
  std::vector<int> combination_order;

 private:
  std::vector<std::string> parameter_names_;
  std::vector<double> parameter_min_;
  std::vector<double> parameter_max_;
  std::vector<double> parameter_default_;
};

struct LoadOptions {
  // Resolves "data:"-prefixed paths in a rig JSON (e.g. "../shared/data"). Other relative paths
  // are relative to the rig JSON's folder.
  std::string data_root;
  // Blendshape vertices that move by at most this (max abs coordinate, mesh units) are dropped
  // from the sparse deltas.
  double delta_tolerance = 1e-7;
  // When set, called with every file's path before the file is read (the rig file, each mesh,
  // an OBJ's material library, a glTF's external buffers and images); it throws to refuse the
  // file, which is then not opened. `rigmap run --inputs-under` confines a job's rigs with it.
  std::function<void(const std::string& path)> check_read;
  // Where a folder of OBJs keeps its cached import (see docs/rigs.md, "Loading OBJs and the rig
  // cache"); empty: the environment variable RIGMAP_CACHE_DIR, and no cache when that is unset too.
  std::string cache_dir;
};

// spec: a *.rig.json path, a folder of OBJs (neutral + one OBJ per shape, the ICT-FaceKit layout),
// a .glb/.gltf file, or "builtin:ict-actor" / "builtin:actor" / "builtin:character"
// (rig/builtin.h). Throws rig::InputError.
Rig load_rig(const std::string& spec, const LoadOptions& options = {});

}  // namespace rig
