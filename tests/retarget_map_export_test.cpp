// The learnt map out (retarget/linear_map.h, retarget/map_scripts.h): a linear model's map
// (contract methods, `auto` parts, input scaling, clamps) computes what Model::apply computes;
// text and csv read back to the same map; non-linear models are refused with the reason.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "retarget/adjustments.h"
#include "retarget/auto_method.h"
#include "retarget/linear_map.h"
#include "retarget/map_scripts.h"
#include "retarget/method.h"
#include "retarget/model.h"
#include "retarget/model_map.h"
#include "sequence/error.h"

namespace {

using retarget::LinearMap;
using retarget::MapFormat;
using retarget::Model;

// A tracker-like take: N frames x D curves in [0, 1], and three controls of them.
struct Take {
  Eigen::MatrixXd X, Y;
  std::vector<std::string> inputs, outputs;
  explicit Take(long N = 120, long D = 6) {
    X.resize(N, D);
    for (long i = 0; i < N; ++i) {
      for (long d = 0; d < D; ++d) {
        X(i, d) = 0.5 + 0.45 * std::sin(0.07 * static_cast<double>(i * (d + 1)) + d);
      }
    }
    Y.resize(N, 3);
    Y.col(0) = 0.9 * X.col(0) + 0.1 * X.col(1);
    Y.col(1) = (X.col(2) - X.col(3)).array() * 1.5 + 0.2;
    Y.col(2) = (X.col(4).array() * X.col(5).array()).matrix();
    for (long d = 0; d < D; ++d) inputs.push_back("curve" + std::to_string(d));
    outputs = {"ctrl_jaw", "ctrl_smile", "ctrl_brow"};
  }
  std::vector<int> labels(int l) const {
    std::vector<int> rows;
    for (int k = 0; k < l; ++k) rows.push_back(static_cast<int>(k * (X.rows() - 1) / (l - 1)));
    return rows;
  }
  Eigen::MatrixXd targets(const std::vector<int>& rows) const {
    Eigen::MatrixXd T(static_cast<long>(rows.size()), Y.cols());
    for (size_t i = 0; i < rows.size(); ++i) T.row(static_cast<long>(i)) = Y.row(rows[i]);
    return T;
  }
  Model fit(const std::string& method, int l = 8) const {
    const std::vector<int> rows = labels(l);
    Model m = retarget::fit(X, rows, targets(rows), retarget::parse_method(method));
    m.input_channels = inputs;
    m.output_channels = outputs;
    return m;
  }
};

// The map as the live rig computes it: clamp(offset + x . w).
Eigen::MatrixXd run_map(const LinearMap& map, const Eigen::MatrixXd& X,
                        const std::vector<std::string>& inputs) {
  Eigen::MatrixXd F(X.rows(), static_cast<long>(map.outputs.size()));
  for (size_t j = 0; j < map.outputs.size(); ++j) {
    const retarget::MapOutput& out = map.outputs[j];
    Eigen::VectorXd y = Eigen::VectorXd::Constant(X.rows(), out.offset);
    for (const retarget::MapTerm& t : out.terms) {
      const long d = std::find(inputs.begin(), inputs.end(), t.source) - inputs.begin();
      EXPECT_LT(d, static_cast<long>(inputs.size())) << t.source;
      y += t.weight * X.col(d);
    }
    F.col(static_cast<long>(j)) = y.cwiseMax(out.lower).cwiseMin(out.upper);
  }
  return F;
}

// The bound map (the reader's side) applied as the `mapping` method applies it.
Eigen::MatrixXd run_bound(const retarget::BoundMap& b, const Eigen::MatrixXd& X) {
  Eigen::MatrixXd F = X * b.weights;
  F.rowwise() += b.offset;
  for (long j = 0; j < F.cols(); ++j) {
    F.col(j) = F.col(j).cwiseMax(b.lower(j)).cwiseMin(b.upper(j));
  }
  return F;
}

TEST(MapExport, ContractLinearMethodsGiveApplysNumbers) {
  const Take take;
  for (const char* method : {"rls-none-linear", "rls-lle-linear", "svr-none-linear"}) {
    const Model m = take.fit(method);
    const LinearMap map = retarget::model_linear_map(m);
    EXPECT_EQ(map.pose, method);
    ASSERT_EQ(map.outputs.size(), 3u);
    EXPECT_EQ(map.outputs[1].control, "ctrl_smile");
    EXPECT_FALSE(std::isfinite(map.outputs[0].lower));
    EXPECT_LE((run_map(map, take.X, take.inputs) - m.apply(take.X)).cwiseAbs().maxCoeff(), 1e-12)
        << method;
  }
}

TEST(MapExport, InputScaleAndClampsAreFoldedIn) {
  const Take take;
  Model m = take.fit("rls-none-linear");
  m.input_scale = Eigen::RowVectorXd::LinSpaced(6, 0.5, 3.0);
  m.output_lower = Eigen::RowVectorXd::Constant(3, -std::numeric_limits<double>::max());
  m.output_upper = Eigen::RowVectorXd::Constant(3, std::numeric_limits<double>::max());
  m.output_lower(0) = 0.2;
  m.output_upper(1) = 0.5;
  const LinearMap map = retarget::model_linear_map(m);
  EXPECT_EQ(map.outputs[0].lower, 0.2);
  EXPECT_FALSE(std::isfinite(map.outputs[0].upper));  // max() is no clamp
  EXPECT_EQ(map.outputs[1].upper, 0.5);
  const Eigen::MatrixXd F = m.apply(take.X);
  EXPECT_GT((F.col(0).array() == 0.2).count(), 0) << "the test needs a clamped frame";
  EXPECT_LE((run_map(map, take.X, take.inputs) - F).cwiseAbs().maxCoeff(), 1e-12);
}

// An `auto` model: its linear parts, each with the part's clamp and then the model's.
TEST(MapExport, LinearAdjustmentsAreFoldedInAndACurveIsRefused) {
  const Take take;
  Model m = take.fit("rls-none-linear");
  m.output_lower = Eigen::RowVectorXd::Constant(3, -std::numeric_limits<double>::max());
  m.output_upper = Eigen::RowVectorXd::Constant(3, std::numeric_limits<double>::max());
  m.output_lower(0) = 0.1;  // the model's own clamp, then the adjustment's gain and clamp
  m.output_upper(0) = 0.8;
  m.adjustments.resize(3);
  m.adjustments[0].gain = 1.5;
  m.adjustments[0].offset = -0.1;
  m.adjustments[0].max = 1.0;
  m.adjustments[1].gain = -0.5;  // a negative gain swaps the clamp's bounds
  m.adjustments[1].offset = 0.3;
  m.adjustments[1].min = 0.0;
  m.adjustments[2].gain = 0.0;  // a constant
  m.adjustments[2].offset = 0.25;
  const LinearMap map = retarget::model_linear_map(m);
  EXPECT_DOUBLE_EQ(map.outputs[0].lower, 1.5 * 0.1 - 0.1);
  EXPECT_DOUBLE_EQ(map.outputs[0].upper, 1.0);
  EXPECT_DOUBLE_EQ(map.outputs[1].lower, 0.0);
  EXPECT_TRUE(map.outputs[2].terms.empty());
  EXPECT_DOUBLE_EQ(map.outputs[2].offset, 0.25);
  const Eigen::MatrixXd F = m.apply(take.X);
  EXPECT_LE((run_map(map, take.X, take.inputs) - F).cwiseAbs().maxCoeff(), 1e-12);
  // The adjusted outputs do move: the fold is not of identities.
  EXPECT_GT(F.col(0).maxCoeff() - F.col(0).minCoeff(), 0.1);
  EXPECT_DOUBLE_EQ(F(7, 2), 0.25);

  m.adjustments[1].curve = {{0.0, 0.0}, {0.5, 0.8}, {1.0, 1.0}};
  try {
    retarget::model_linear_map(m);
    ADD_FAILURE() << "a response curve was exported as a linear map";
  } catch (const rigmap::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("output 'ctrl_smile' has a response curve"),
              std::string::npos)
        << e.what();
  }
}

TEST(MapExport, AutoPartsAndTheirClamps) {
  const Take take;
  const std::vector<int> rows = take.labels(8);
  retarget::AutoOptions o;
  o.rig_min = {0.0, -1.0, 0.7};
  o.rig_max = {1.0, 1.0, 1.0};
  Model m = retarget::fit_auto(take.X, rows, take.targets(rows), {}, o, nullptr, take.inputs);
  m.input_channels = take.inputs;
  m.output_channels = take.outputs;
  ASSERT_TRUE(m.is_auto());
  // Each part's own clamp, within the model's for outputs 0 and 1, disjoint from it for output 2
  // (which is then 0.7, the model's bound, everywhere).
  for (size_t p = 0; p < m.parts.size(); ++p) {
    const long n = static_cast<long>(m.part_outputs[p].size());
    m.parts[p].output_lower = Eigen::RowVectorXd::Constant(n, 0.1);
    m.parts[p].output_upper = Eigen::RowVectorXd::Constant(n, 0.6);
  }
  const LinearMap map = retarget::model_linear_map(m);
  const Eigen::MatrixXd F = m.apply(take.X);
  EXPECT_EQ(F.col(2).minCoeff(), 0.7);
  EXPECT_EQ(map.outputs[2].lower, 0.7);
  EXPECT_EQ(map.outputs[2].upper, 0.7);
  EXPECT_EQ(map.outputs[1].lower, 0.1);
  EXPECT_LE((run_map(map, take.X, take.inputs) - F).cwiseAbs().maxCoeff(), 1e-12);
  for (size_t p = 0; p < m.parts.size(); ++p) {
    for (int j : m.part_outputs[p]) {
      const retarget::OutputMap om = retarget::output_map(m, j);
      EXPECT_EQ(om.part, &m.parts[p]);
      EXPECT_TRUE(om.linear);
    }
  }
}

TEST(MapExport, KernelModelsAreRefusedWithTheReason) {
  const Take take;
  for (const char* method : {"rls-lle-rbf", "svr-none-poly"}) {
    const Model m = take.fit(method);
    try {
      retarget::model_linear_map(m);
      ADD_FAILURE() << method << " was exported";
    } catch (const rigmap::InputError& e) {
      const std::string what = e.what();
      const std::string kind = std::string(method).find("rbf") != std::string::npos
                                   ? "output 'ctrl_jaw' is an rbf kernel ridge on "
                                   : "output 'ctrl_jaw' is a poly kernel SVR on ";
      EXPECT_NE(what.find(kind), std::string::npos) << what;
      EXPECT_NE(what.find(" landmarks, not a linear map"), std::string::npos) << what;
    }
  }
  // An `auto` model with an rbf part names the first output it computes.
  Model a = take.fit("rls-none-linear");
  Model whole;
  whole.bias = Eigen::RowVectorXd::Zero(3);
  whole.input_mean = a.input_mean;
  whole.input_std = a.input_std;
  whole.input_channels = take.inputs;
  whole.output_channels = take.outputs;
  whole.parts = {a, take.fit("rls-none-rbf")};
  whole.part_outputs = {{0, 2}, {1}};
  whole.part_labels = {"raw", "rbf"};
  try {
    retarget::model_linear_map(whole);
    ADD_FAILURE() << "auto with an rbf part was exported";
  } catch (const rigmap::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("output 'ctrl_smile' is an rbf kernel ridge on"),
              std::string::npos)
        << e.what();
  }
}

TEST(MapExport, TextAndCsvReadBackToTheSameMap) {
  const Take take;
  Model m = take.fit("rls-none-linear");
  m.output_lower = Eigen::RowVectorXd::Constant(3, -std::numeric_limits<double>::max());
  m.output_upper = Eigen::RowVectorXd::Constant(3, std::numeric_limits<double>::max());
  m.output_lower(2) = 0.05;
  m.output_upper(2) = 0.25;
  m.weights(3, 0) = 0.0;  // a term the map leaves out
  const LinearMap map = retarget::model_linear_map(m);
  for (const MapFormat format : {MapFormat::kText, MapFormat::kCsv}) {
    const std::string text = retarget::format_linear_map(map, format);
    const LinearMap back = retarget::parse_linear_map(text, "map", format);
    EXPECT_EQ(back.pose, format == MapFormat::kText ? map.pose : back.pose);
    ASSERT_EQ(back.outputs.size(), map.outputs.size()) << text;
    for (size_t j = 0; j < map.outputs.size(); ++j) {
      const retarget::MapOutput &a = map.outputs[j], &b = back.outputs[j];
      EXPECT_EQ(a.control, b.control);
      EXPECT_EQ(a.offset, b.offset);  // 17 digits: the same doubles
      EXPECT_EQ(a.lower, b.lower);
      EXPECT_EQ(a.upper, b.upper);
      // (text: in the order of the source blocks)
      std::map<std::string, double> wa, wb;
      for (const retarget::MapTerm& t : a.terms) wa[t.source] = t.weight;
      for (const retarget::MapTerm& t : b.terms) wb[t.source] = t.weight;
      EXPECT_EQ(wa, wb) << a.control;
      EXPECT_EQ(b.terms.size(), a.terms.size());
    }
    EXPECT_EQ(retarget::format_linear_map(back, format), text);
    const retarget::BoundMap bound = retarget::bind_linear_map(back, take.inputs, take.outputs);
    EXPECT_LE((run_bound(bound, take.X) - m.apply(take.X)).cwiseAbs().maxCoeff(), 1e-9);
  }
}

TEST(MapExport, NamesAFormatCannotHoldAreRefused) {
  LinearMap map;
  map.outputs.push_back({"ctrl jaw", {{"JawOpen", 1.0, 0}}, 0.0});
  EXPECT_THROW(retarget::format_linear_map(map, MapFormat::kText), rigmap::InputError);
  map.outputs[0].control = "ctrl,jaw";
  EXPECT_NO_THROW(retarget::format_linear_map(map, MapFormat::kText));
  EXPECT_THROW(retarget::format_linear_map(map, MapFormat::kCsv), rigmap::InputError);
  map.outputs[0].control = "ctrl_jaw";
  map.outputs[0].terms[0].weight = std::nan("");
  EXPECT_THROW(retarget::format_linear_map(map, MapFormat::kCsv), rigmap::InputError);
  EXPECT_THROW(retarget::format_linear_map(map, MapFormat::kMayaPy), rigmap::InputError);
}

TEST(MapExport, ScriptsHoldTheMapAndTheirOptions) {
  LinearMap map;
  map.pose = "auto";
  map.outputs.push_back({"ctrl_jaw", {{"JawOpen", 0.25, 0}, {"Mouth\"Close", -1e-05, 0}}, 0.5});
  map.outputs[0].lower = 0.0;
  retarget::MayaScriptOptions maya;
  maya.target = "{control}.translateY";
  const std::string py = retarget::maya_script(map, maya, "model.json");
  EXPECT_NE(py.find("import maya.cmds as cmds"), std::string::npos);
  EXPECT_NE(py.find("TARGET = \"{control}.translateY\""), std::string::npos);
  EXPECT_NE(py.find("(\"ctrl_jaw\", 0.5, 0.0, None, ["), std::string::npos) << py;
  EXPECT_NE(py.find("(\"Mouth\\\"Close\", -1.0000000000000001e-05),"), std::string::npos) << py;
  maya.target = "ctrl.translateY";
  EXPECT_THROW(retarget::maya_script(map, maya, ""), rigmap::InputError);
  retarget::BlenderScriptOptions blender;
  blender.shape_keys = false;
  const std::string bpy = retarget::blender_script(map, blender, "model.json");
  EXPECT_NE(bpy.find("import bpy"), std::string::npos);
  EXPECT_NE(bpy.find("SHAPE_KEYS = False"), std::string::npos);
  EXPECT_NE(bpy.find("driver.type = \"SCRIPTED\""), std::string::npos);
}

}  // namespace
