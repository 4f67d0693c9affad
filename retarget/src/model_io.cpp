#include "retarget/model_io.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "adjustments_json.h"
#include "base/atomic_file.h"
#include "sequence/error.h"
#include "sequence/json_place.h"

namespace retarget {
namespace {

using nlohmann::json;

json matrix_rows(const Eigen::MatrixXd& M) {
  json rows = json::array();
  for (long i = 0; i < M.rows(); ++i) {
    json r = json::array();
    for (long j = 0; j < M.cols(); ++j) r.push_back(M(i, j));
    rows.push_back(r);
  }
  return rows;
}

json vector_json(const Eigen::RowVectorXd& v) {
  json a = json::array();
  for (long i = 0; i < v.size(); ++i) a.push_back(v(i));
  return a;
}

class Reader {
 public:
  Reader(const json& j, std::string file) : j_(j), file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& found,
                         const std::string& expected) const {
    throw InputError(file_, 0, 0, "key '" + key + "': found " + found + ", expected " + expected);
  }

  const json& at(const json& parent, const std::string& key, const std::string& path) const {
    if (!parent.is_object() || !parent.contains(key)) fail(path, "nothing", "a value");
    return parent.at(key);
  }

  double number(const json& parent, const std::string& key, const std::string& path) const {
    const json& v = at(parent, key, path);
    if (!v.is_number()) fail(path, v.dump(), "a number");
    const double d = v.get<double>();
    if (!std::isfinite(d)) fail(path, v.dump(), "a finite number");
    return d;
  }

  int integer(const json& parent, const std::string& key, const std::string& path) const {
    const json& v = at(parent, key, path);
    if (!v.is_number_integer()) fail(path, v.dump(), "an integer");
    return v.get<int>();
  }

  std::string string(const json& parent, const std::string& key, const std::string& path) const {
    const json& v = at(parent, key, path);
    if (!v.is_string()) fail(path, v.dump(), "a string");
    return v.get<std::string>();
  }

  std::vector<std::string> strings(const std::string& key) const {
    const json& v = at(j_, key, key);
    if (!v.is_array()) fail(key, v.dump(), "an array of strings");
    std::vector<std::string> out;
    for (const json& s : v) {
      if (!s.is_string()) fail(key, s.dump(), "a string");
      out.push_back(s.get<std::string>());
    }
    return out;
  }

  Eigen::RowVectorXd vector(const std::string& key, long expected_size) const {
    const json& v = at(j_, key, key);
    if (!v.is_array()) fail(key, v.dump().substr(0, 40), "an array of numbers");
    if (expected_size >= 0 && static_cast<long>(v.size()) != expected_size) {
      fail(key, std::to_string(v.size()) + " numbers", std::to_string(expected_size));
    }
    Eigen::RowVectorXd out(v.size());
    for (size_t i = 0; i < v.size(); ++i) {
      if (!v[i].is_number() || !std::isfinite(v[i].get<double>())) {
        fail(key + "[" + std::to_string(i) + "]", v[i].dump(), "a finite number");
      }
      out(static_cast<long>(i)) = v[i].get<double>();
    }
    return out;
  }

  Eigen::MatrixXd matrix(const std::string& key, long cols) const {
    const json& v = at(j_, key, key);
    if (!v.is_array()) fail(key, v.dump().substr(0, 40), "an array of rows");
    Eigen::MatrixXd out(static_cast<long>(v.size()), cols);
    for (size_t i = 0; i < v.size(); ++i) {
      const std::string k = key + "[" + std::to_string(i) + "]";
      if (!v[i].is_array() || static_cast<long>(v[i].size()) != cols) {
        fail(k, v[i].dump().substr(0, 40), "an array of " + std::to_string(cols) + " numbers");
      }
      for (long c = 0; c < cols; ++c) {
        const json& x = v[i][static_cast<size_t>(c)];
        if (!x.is_number() || !std::isfinite(x.get<double>())) {
          fail(k + "[" + std::to_string(c) + "]", x.dump(), "a finite number");
        }
        out(static_cast<long>(i), c) = x.get<double>();
      }
    }
    return out;
  }

  const json& j_;
  std::string file_;
};

Model model_from_json_impl(const nlohmann::json& j, const std::string& file);

// Version 2: input_scale, output_lower/upper and the parts of an `auto` model.
void read_extensions(const Reader& r, const json& j, const std::string& file, Model& m) {
  const long D = m.input_mean.size(), n = m.bias.size();
  if (j.contains("input_scale")) m.input_scale = r.vector("input_scale", D);
  if (j.contains("neutral")) m.neutral = r.vector("neutral", D);
  if (j.contains("output_lower") || j.contains("output_upper")) {
    m.output_lower = r.vector("output_lower", n);
    m.output_upper = r.vector("output_upper", n);
  }
  if (!j.contains("parts")) return;
  const json& parts = j.at("parts");
  if (!parts.is_array() || parts.empty()) r.fail("parts", parts.dump().substr(0, 40), "an array");
  std::vector<int> seen(static_cast<size_t>(n), 0);
  for (size_t p = 0; p < parts.size(); ++p) {
    const std::string key = "parts[" + std::to_string(p) + "]";
    const json& part = parts[p];
    m.part_labels.push_back(r.string(part, "label", key + ".label"));
    const json& outs = r.at(part, "outputs", key + ".outputs");
    if (!outs.is_array()) r.fail(key + ".outputs", outs.dump(), "an array of output indices");
    std::vector<int> o;
    for (const json& v : outs) {
      if (!v.is_number_integer() || v.get<long>() < 0 || v.get<long>() >= n ||
          seen[static_cast<size_t>(v.get<long>())]++) {
        r.fail(key + ".outputs", v.dump(),
               "each output index 0.." + std::to_string(n - 1) + " once");
      }
      o.push_back(v.get<int>());
    }
    Model sub = model_from_json_impl(r.at(part, "model", key + ".model"), file);
    if (sub.input_dim() != D || sub.output_dim() != static_cast<int>(o.size())) {
      r.fail(
          key + ".model",
          std::to_string(sub.input_dim()) + " -> " + std::to_string(sub.output_dim()) + " channels",
          std::to_string(D) + " -> " + std::to_string(o.size()));
    }
    m.part_outputs.push_back(o);
    m.parts.push_back(std::move(sub));
  }
  for (long i = 0; i < n; ++i) {
    if (!seen[static_cast<size_t>(i)])
      r.fail("parts", "no part for output " + std::to_string(i), "one");
  }
}

// Version 3: the adjustments after the model (retarget/adjustments.h).
void read_adjustments(const json& j, const std::string& file, Model& m) {
  if (!j.contains("adjustments")) return;
  AdjustmentSpec spec;
  try {
    spec = detail::adjustments_from_json(j.at("adjustments"));
  } catch (const detail::AdjustmentKeyError& e) {
    throw InputError(
        file, 0, 0,
        "key '" + detail::adjustment_key_path("adjustments", e.steps) + "': " + e.message);
  }
  for (AdjustmentEntry& e : spec.entries) e.where = file + ": key 'adjustments." + e.output + "'";
  m.adjustments = bind_adjustments(spec, m.output_names());
}

json model_to_json(const Model& m) {
  const MethodOptions& o = m.options;
  json j;
  j["format"] = "rigmap-model";
  j["version"] = 1;
  j["method"] = method_name(o);
  j["options"] = {{"solver", solver_name(o.solver)},
                  {"regularizer", regularizer_name(o.regularizer)},
                  {"kernel", kernel_name(o.kernel)},
                  {"neighbors", o.neighbors},
                  {"alpha", o.alpha},
                  {"beta", o.beta},
                  {"gamma", o.gamma},
                  {"degree", o.degree},
                  {"coef0", o.coef0},
                  {"C", o.C},
                  {"epsilon", o.epsilon},
                  {"tol", o.tol},
                  {"landmarks", o.landmarks},
                  {"lle_reg", o.lle_reg}};
  j["input_channels"] = m.input_channels;
  j["output_channels"] = m.output_channels;
  j["input_mean"] = vector_json(m.input_mean);
  j["input_std"] = vector_json(m.input_std);
  j["landmarks"] = matrix_rows(m.landmarks);
  j["weights"] = matrix_rows(m.weights);
  j["bias"] = vector_json(m.bias);
  j["fit_frames"] = m.fit_frames;
  j["num_labels"] = m.num_labels;
  j["feature_rank"] = m.feature_rank;
  j["svr_converged"] = m.svr_converged;
  // Method auto's pieces (version 2; a version-1 reader refuses the file instead of misreading it).
  const bool extended =
      m.is_auto() || m.input_scale.size() > 0 || m.output_lower.size() > 0 || m.neutral.size() > 0;
  if (extended) j["version"] = 2;
  if (m.input_scale.size() > 0) j["input_scale"] = vector_json(m.input_scale);
  if (m.neutral.size() > 0) j["neutral"] = vector_json(m.neutral);
  if (m.output_lower.size() > 0) {
    j["output_lower"] = vector_json(m.output_lower);
    j["output_upper"] = vector_json(m.output_upper);
  }
  if (m.is_auto()) {
    j["method"] = "auto";
    json parts = json::array();
    for (size_t p = 0; p < m.parts.size(); ++p) {
      parts.push_back({{"label", m.part_labels[p]},
                       {"outputs", m.part_outputs[p]},
                       {"model", model_to_json(m.parts[p])}});
    }
    j["parts"] = parts;
  }
  // Version 3: a reader of versions 1 and 2 refuses the file rather than drop the adjustments.
  if (!m.adjustments.empty()) {
    j["version"] = 3;
    j["adjustments"] = detail::adjustments_to_json(m.adjustments, m.output_names());
  }
  if (m.hand_made_map) {
    j["method"] = "mapping";
    j["map_file"] = m.map_file;
  }
  return j;
}

Model model_from_json_impl(const json& j, const std::string& file) {
  Reader r(j, file);
  if (!j.is_object()) r.fail("(top level)", j.type_name(), "a JSON object");
  if (r.string(j, "format", "format") != "rigmap-model") {
    r.fail("format", j.at("format").dump(), "\"rigmap-model\"");
  }
  const int version = r.integer(j, "version", "version");
  if (version < 1 || version > 3) r.fail("version", j.at("version").dump(), "1, 2 or 3");
  Model m;
  const json& o = r.at(j, "options", "options");
  try {
    m.options.solver = parse_solver(r.string(o, "solver", "options.solver"));
    m.options.regularizer = parse_regularizer(r.string(o, "regularizer", "options.regularizer"));
    m.options.kernel = parse_kernel(r.string(o, "kernel", "options.kernel"));
  } catch (const InputError& e) {
    throw InputError(file, 0, 0, std::string("key 'options': ") + e.what());
  }
  m.options.neighbors = r.integer(o, "neighbors", "options.neighbors");
  m.options.alpha = r.number(o, "alpha", "options.alpha");
  m.options.beta = r.number(o, "beta", "options.beta");
  m.options.gamma = r.number(o, "gamma", "options.gamma");
  m.options.degree = r.integer(o, "degree", "options.degree");
  m.options.coef0 = r.number(o, "coef0", "options.coef0");
  m.options.C = r.number(o, "C", "options.C");
  m.options.epsilon = r.number(o, "epsilon", "options.epsilon");
  m.options.tol = r.number(o, "tol", "options.tol");
  m.options.landmarks = r.integer(o, "landmarks", "options.landmarks");
  m.options.lle_reg = r.number(o, "lle_reg", "options.lle_reg");
  if (m.options.kernel != KernelType::kLinear && !(m.options.gamma > 0)) {
    r.fail("options.gamma", o.at("gamma").dump(), "a number > 0 (resolved at fit time)");
  }
  m.input_channels = r.strings("input_channels");
  m.output_channels = r.strings("output_channels");
  m.input_mean = r.vector("input_mean", -1);
  const long D = m.input_mean.size();
  if (D < 1) r.fail("input_mean", "an empty array", "one number per input channel");
  if (!m.input_channels.empty() && static_cast<long>(m.input_channels.size()) != D) {
    r.fail("input_channels", std::to_string(m.input_channels.size()) + " names",
           std::to_string(D) + " (the length of input_mean)");
  }
  m.input_std = r.vector("input_std", D);
  m.bias = r.vector("bias", -1);
  const long n = m.bias.size();
  if (n < 1) r.fail("bias", "an empty array", "one number per output channel");
  if (!m.output_channels.empty() && static_cast<long>(m.output_channels.size()) != n) {
    r.fail("output_channels", std::to_string(m.output_channels.size()) + " names",
           std::to_string(n) + " (the length of bias)");
  }
  m.landmarks = r.matrix("landmarks", D);
  m.weights = r.matrix("weights", n);
  if (version >= 2) read_extensions(r, j, file, m);
  read_adjustments(j, file, m);
  if (j.contains("method") && j.at("method") == "mapping") {
    m.hand_made_map = true;
    if (j.contains("map_file")) m.map_file = r.string(j, "map_file", "map_file");
  }
  if (m.is_auto()) {
    m.fit_frames = r.integer(j, "fit_frames", "fit_frames");
    m.num_labels = r.integer(j, "num_labels", "num_labels");
    m.feature_rank = r.integer(j, "feature_rank", "feature_rank");
    return m;
  }
  const long expected_rows = m.options.kernel == KernelType::kLinear ? D : m.landmarks.rows();
  if (m.options.kernel != KernelType::kLinear && m.landmarks.rows() < 1) {
    r.fail("landmarks", "no rows", "the landmarks of a kernel model");
  }
  if (m.weights.rows() != expected_rows) {
    r.fail("weights", std::to_string(m.weights.rows()) + " rows",
           std::to_string(expected_rows) + (m.options.kernel == KernelType::kLinear
                                                ? " (one per input channel)"
                                                : " (one per landmark)"));
  }
  m.fit_frames = r.integer(j, "fit_frames", "fit_frames");
  m.num_labels = r.integer(j, "num_labels", "num_labels");
  m.feature_rank = r.integer(j, "feature_rank", "feature_rank");
  const json& conv = r.at(j, "svr_converged", "svr_converged");
  if (!conv.is_boolean()) r.fail("svr_converged", conv.dump(), "true or false");
  m.svr_converged = conv.get<bool>();
  return m;
}

json notes_json(const ModelFileNotes& notes) {
  json j = json::object();
  if (!notes.caption.empty()) j["caption"] = notes.caption;
  if (notes.selection) {
    const SelectionRecord& s = *notes.selection;
    json sel = {{"criterion", "loo"}, {"loo_mse", s.loo_mse}, {"candidates", s.candidates}};
    if (s.chosen) {
      sel["alpha"] = s.chosen->alpha;
      sel["beta"] = s.chosen->beta;
      sel["gamma"] = s.chosen->gamma;
      sel["C"] = s.chosen->C;
      sel["epsilon"] = s.chosen->epsilon;
    }
    j["selection"] = sel;
  }
  if (!notes.auto_choices.empty()) j["auto_choices"] = notes.auto_choices;
  if (notes.smooth_seconds > 0) j["smooth_seconds"] = notes.smooth_seconds;
  return j;
}

}  // namespace

std::string model_to_json_text(const Model& model, const ModelFileNotes& notes) {
  json j = model_to_json(model);
  j.update(notes_json(notes));
  // dump() writes doubles with the shortest text that reads back exactly.
  return j.dump(1) + "\n";
}

Model model_from_json_text(const std::string& text, const std::string& file) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    const JsonPlace at = json_byte_place(text, e.byte);
    throw InputError(file, at.line, at.column,
                     "not valid JSON (a rigmap model file was expected): " + std::string(e.what()));
  } catch (const json::exception& e) {  // e.g. out_of_range.406: a number too large for a double
    throw InputError(file, 0, 0,
                     "not valid JSON (a rigmap model file was expected): " + std::string(e.what()));
  }
  return model_from_json_impl(j, file);
}

void save_model(const Model& model, const std::string& path, const ModelFileNotes& notes) {
  const std::string text = model_to_json_text(model, notes);
  rigmap::write_file_atomically(path, [&](std::ostream& out) { out << text; });
}

Model load_model(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, 0, "cannot open the model file");
  std::stringstream ss;
  ss << in.rdbuf();
  return model_from_json_text(ss.str(), path);
}

double model_smooth_seconds(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const json j = json::parse(in, nullptr, false);
  if (j.is_object() && j.contains("smooth_seconds") && j["smooth_seconds"].is_number()) {
    const double s = j["smooth_seconds"].get<double>();
    if (std::isfinite(s) && s >= 0) return s;
  }
  return 0.0;
}

}  // namespace retarget
