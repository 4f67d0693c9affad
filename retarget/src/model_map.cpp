#include "retarget/model_map.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace retarget {
namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

std::string name_of(const std::vector<std::string>& names, long i, const char* prefix) {
  return i < static_cast<long>(names.size()) ? names[static_cast<size_t>(i)]
                                             : prefix + std::to_string(i);
}

}  // namespace

std::string output_map_line(const Model& model, int output, int max_terms) {
  if (output < 0 || output >= model.output_dim()) {
    throw std::out_of_range("output_map_line: no output " + std::to_string(output));
  }
  // The part computing this output and its column there.
  const Model* part = &model;
  long column = output;
  for (size_t p = 0; p < model.parts.size(); ++p) {
    const std::vector<int>& outs = model.part_outputs[p];
    const auto it = std::find(outs.begin(), outs.end(), output);
    if (it != outs.end()) {
      part = &model.parts[p];
      column = it - outs.begin();
    }
  }
  std::string line = name_of(model.output_channels, output, "y") + " =";
  const bool linear = part->options.kernel == KernelType::kLinear;
  if (!linear) {
    line += " " + std::string(kernel_name(part->options.kernel)) + " kernel " +
            (part->options.solver == Solver::kRls ? "ridge" : "SVR") + " on " +
            std::to_string(part->landmarks.rows()) + " landmarks (not a linear map)";
  } else {
    // x.(s w) when the part scales its inputs.
    Eigen::VectorXd w = part->weights.col(column);
    if (part->input_scale.size() == w.size()) w = w.cwiseProduct(part->input_scale.transpose());
    std::vector<long> order;
    for (long d = 0; d < w.size(); ++d) {
      if (w(d) != 0.0) order.push_back(d);
    }
    std::stable_sort(order.begin(), order.end(),
                     [&](long a, long b) { return std::abs(w(a)) > std::abs(w(b)); });
    const size_t shown = std::min(order.size(), static_cast<size_t>(std::max(0, max_terms)));
    for (size_t t = 0; t < shown; ++t) {
      const double v = w(order[t]);
      line += t == 0 ? (v < 0 ? " -" : "") : (v < 0 ? " -" : " +");
      line += " " + num(std::abs(v)) + " " + name_of(model.input_channels, order[t], "x");
    }
    if (shown < order.size()) {
      line += " + ... (" + std::to_string(order.size() - shown) +
              " more terms, each |w| <= " + num(std::abs(w(order[shown]))) + ")";
    }
    const double b = part->bias(column);
    if (order.empty()) {
      line += " " + num(b);
    } else if (b != 0.0) {
      line += (b < 0 ? " - " : " + ") + num(std::abs(b));
    }
  }
  if (model.output_lower.size() > output) {
    const double lo = model.output_lower(output), hi = model.output_upper(output);
    const double big = std::numeric_limits<double>::max();
    if (lo > -big || hi < big) {
      line += "  [clamped to " + (lo > -big ? num(lo) : std::string("-inf")) + ".." +
              (hi < big ? num(hi) : std::string("inf")) + "]";
    }
  }
  return line;
}

std::vector<std::string> output_map_lines(const Model& model, int max_terms) {
  std::vector<std::string> lines;
  for (int j = 0; j < model.output_dim(); ++j)
    lines.push_back(output_map_line(model, j, max_terms));
  return lines;
}

}  // namespace retarget
