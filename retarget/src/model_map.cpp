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

void then_clamp(double& lower, double& upper, double lo, double hi) {
  if (lo > hi) lo = hi;  // min(max(y, lo), hi) is hi everywhere
  if (upper < lo) {
    lower = upper = lo;  // every earlier result lies below lo
  } else if (lower > hi) {
    lower = upper = hi;
  } else {
    lower = std::max(lower, lo);
    upper = std::min(upper, hi);
  }
}

OutputMap output_map(const Model& model, int output) {
  if (output < 0 || output >= model.output_dim()) {
    throw std::out_of_range("output_map: no output " + std::to_string(output));
  }
  OutputMap m;
  // The part computing this output and its column there.
  m.part = &model;
  m.column = output;
  for (size_t p = 0; p < model.parts.size(); ++p) {
    const std::vector<int>& outs = model.part_outputs[p];
    const auto it = std::find(outs.begin(), outs.end(), output);
    if (it != outs.end()) {
      m.part = &model.parts[p];
      m.column = it - outs.begin();
    }
  }
  const Model& part = *m.part;
  m.linear = part.options.kernel == KernelType::kLinear;
  if (!m.linear) {
    m.kind = std::string(kernel_name(part.options.kernel)) + " kernel " +
             (part.options.solver == Solver::kRls ? "ridge" : "SVR") + " on " +
             std::to_string(part.landmarks.rows()) + " landmarks";
  } else {
    // x.(s w) when the part scales its inputs.
    m.weights = part.weights.col(m.column);
    if (part.input_scale.size() == m.weights.size()) {
      m.weights = m.weights.cwiseProduct(part.input_scale.transpose());
    }
    m.bias = part.bias(m.column);
  }
  // apply() clamps with min(max(y, lo), hi): the part's clamp, then the model's. +-max: none.
  const double inf = std::numeric_limits<double>::infinity();
  const double big = std::numeric_limits<double>::max();
  m.lower = -inf;
  m.upper = inf;
  auto clamp_of = [&](const Eigen::RowVectorXd& lower, const Eigen::RowVectorXd& upper, long j) {
    if (lower.size() <= j) return;
    then_clamp(m.lower, m.upper, lower(j) > -big ? lower(j) : -inf,
               upper(j) < big ? upper(j) : inf);
  };
  if (m.part != &model) clamp_of(part.output_lower, part.output_upper, m.column);
  clamp_of(model.output_lower, model.output_upper, output);
  return m;
}

std::string output_map_line(const Model& model, int output, int max_terms) {
  if (output < 0 || output >= model.output_dim()) {
    throw std::out_of_range("output_map_line: no output " + std::to_string(output));
  }
  const OutputMap m = output_map(model, output);
  std::string line = name_of(model.output_channels, output, "y") + " =";
  if (!m.linear) {
    line += " " + m.kind + " (not a linear map)";
  } else {
    const Eigen::VectorXd& w = m.weights;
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
    const double b = m.bias;
    if (order.empty()) {
      line += " " + num(b);
    } else if (b != 0.0) {
      line += (b < 0 ? " - " : " + ") + num(std::abs(b));
    }
  }
  if (std::isfinite(m.lower) || std::isfinite(m.upper)) {
    line += "  [clamped to " + (std::isfinite(m.lower) ? num(m.lower) : std::string("-inf")) +
            ".." + (std::isfinite(m.upper) ? num(m.upper) : std::string("inf")) + "]";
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
