#pragma once
// What a fitted model learnt, one readable line per output:
//   mouth_open = 0.93 JawOpen + 0.21 MouthLowerDownLeft - 0.05 BrowInnerUpLeft + 0.02
// For a linear map (a contract method with the linear kernel, or a linear part of an `auto`
// model, retarget/auto_method.h): the nonzero weights, largest magnitude first (ties to the
// earlier channel), at most max_terms of them and then "+ ... (K more terms, each |w| < W)",
// then the bias; weights printed to 3 significant digits. An output clamped to a range ends in
// "  [clamped to LO..HI]". A kernel part is not a linear map: the line says what it is instead
// ("mouth_open = rbf kernel ridge on 15 landmarks").
// Channel names come from the model (input_channels, output_channels), else "x3" and "y1".

#include <Eigen/Core>
#include <string>
#include <vector>

#include "retarget/model.h"

namespace retarget {

// How the model computes one output, as apply() does: the part that computes it (the model
// itself, or an `auto` part) and its column there. A linear part gives
//   y = x . weights + bias   over the model's D inputs (the part's input scaling folded in),
// then clamped to [lower, upper]: the part's clamp and then the model's, as one range (-inf / inf
// where there is none). A kernel part is not a linear map: `kind` says what it is instead
// ("rbf kernel ridge on 15 landmarks") and weights is empty.
struct OutputMap {
  const Model* part = nullptr;
  long column = 0;
  bool linear = false;
  std::string kind;
  Eigen::VectorXd weights;
  double bias = 0.0;
  double lower = 0.0, upper = 0.0;
};

// Throws std::out_of_range for an output the model does not have.
OutputMap output_map(const Model& model, int output);

// Two clamps one after the other as one: [lower, upper] becomes the range that
// min(max(min(max(y, lower), upper), lo), hi) gives (a single value when the two are disjoint).
// -inf / inf: no bound.
void then_clamp(double& lower, double& upper, double lo, double hi);

// Throws std::out_of_range for an output the model does not have.
std::string output_map_line(const Model& model, int output, int max_terms = 8);

// One line per output, in output order.
std::vector<std::string> output_map_lines(const Model& model, int max_terms = 8);

}  // namespace retarget
