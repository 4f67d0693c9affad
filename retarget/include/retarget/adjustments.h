#pragma once
// Adjustments after the model: what an artist tunes per output without re-posing examples (the
// gain, offset, clamp and response curve of Unity's ARKit mapping evaluators and of Live Link
// curve remapping in Unreal). For each output y of the model (after the model's own clamp):
//
//   y' = curve(clamp(gain * y + offset, min, max))
//
//   gain, offset  linear: y -> gain * y + offset. A linear map's weights and bias fold them in
//                 (weights * gain, bias * gain + offset).
//   min, max      a clamp of the linear result (-inf / +inf: no bound). Not linear, but a clamp
//                 composes with a clamp: a linear map keeps [min, max] as its clamp.
//   curve         piecewise linear through points [input, output], inputs strictly increasing,
//                 outputs in any order (monotone or not). Outside the points it holds the end
//                 values (Unity's clamped wrap mode, Unreal's constant extrapolation). Not
//                 linear: a linear map cannot fold a curve.
//
// The doors (docs/adjustments.md): `--adjust "mouth_open:gain=1.2,offset=0.05"` (also
// min=, max=, curve=IN:OUT;IN:OUT;...), `--adjustments adj.json` (an object: output name ->
// {"gain", "offset", "min", "max", "curve": [[in, out], ...]}), a job method's "adjust" (the
// same object), Python's `adjust=`. Each names outputs; bind_adjustments() resolves the names
// against a model's outputs. A model saves its adjustments (Model::adjustments) and apply()
// applies them.

#include <Eigen/Core>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace retarget {

struct CurvePoint {
  double input = 0.0;
  double output = 0.0;
};

// One output's adjustment. The default is the identity.
struct OutputAdjustment {
  double gain = 1.0;
  double offset = 0.0;
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  std::vector<CurvePoint> curve;  // empty: none; else >= 2 points, inputs strictly increasing

  bool is_identity() const;
  bool is_linear() const { return curve.empty(); }  // gain, offset and the clamp only
  // The adjusted value of one output value.
  double apply(double y) const;
};

// The curve at x: linear between the points, the end values outside them. `curve` non-empty.
double evaluate_curve(const std::vector<CurvePoint>& curve, double x);

// Adjustments as a door reads them, by output name, before they are bound to a model's outputs.
// Each entry sets only the keys it names, so that `--adjust` on `apply` can change the gain of a
// saved adjustment and keep its curve.
struct AdjustmentEntry {
  std::string output;  // as written
  std::string where;   // where it was read, for messages: "--adjust", "adj.json:3:3", "adjust"
  std::optional<double> gain, offset, min, max;
  std::optional<std::vector<CurvePoint>> curve;
};
struct AdjustmentSpec {
  std::vector<AdjustmentEntry> entries;  // in the order given; a later entry's keys win
  bool empty() const { return entries.empty(); }
  void append(const AdjustmentSpec& more);
};

// One `--adjust` value: "OUTPUT:KEY=VALUE,KEY=VALUE,..." with keys gain, offset, min, max (numbers;
// min/max also "none" for no bound) and curve ("IN:OUT;IN:OUT;..." with >= 2 points sorted by
// input). Throws InputError naming `flag` and the key on bad text.
AdjustmentSpec parse_adjust_flag(const std::string& text, const std::string& flag = "--adjust");

// The JSON form: an object of output name -> {"gain", "offset", "min", "max", "curve"}. `file`
// and `key_prefix` name it in messages; with `locate`, a message also gives the line and column
// of the key in `text` (a file's text as written: `adj.json:4:17: mouth_open.curve[2]: ...`).
// Throws InputError on text that is not JSON, an unknown key, a value of the wrong type, a
// non-finite number, a curve with fewer than 2 points or inputs not strictly increasing.
AdjustmentSpec parse_adjustments_json(const std::string& text, const std::string& file,
                                      const std::string& key_prefix = "", bool locate = true);
// An --adjustments file (parse_adjustments_json with the file's name and places).
AdjustmentSpec read_adjustments_file(const std::string& path);

// The adjustment of every output (n entries, in output order) after `spec`'s entries are laid
// over `base` (n entries, or empty for the identity) key by key. Empty when every output's is
// the identity. Throws InputError(where) for an output not in `outputs` (listing them) and for an
// output whose min ends up above its max.
std::vector<OutputAdjustment> bind_adjustments(const AdjustmentSpec& spec,
                                               const std::vector<std::string>& outputs,
                                               const std::vector<OutputAdjustment>& base = {});

// F: N x n, column j adjusted by adjustments[j]; `adjustments` empty (no change) or n entries.
void apply_adjustments(const std::vector<OutputAdjustment>& adjustments, Eigen::MatrixXd& F);

// The adjustment in the --adjust syntax, the identity's keys left out ("gain=1.2,offset=0.05,
// curve=0:0;0.5:0.7;1:1"; "" for the identity); numbers in their shortest exact text, so that
// parse_adjust_flag("name:" + text) gives the same adjustment back.
std::string format_adjustment(const OutputAdjustment& adjustment);

// "mouth_open: gain=1.2,offset=0.05" for each output whose adjustment is not the identity, in
// output order; `names` one per adjustment (else "p0", "p1", ...).
std::vector<std::string> adjustment_lines(const std::vector<OutputAdjustment>& adjustments,
                                          const std::vector<std::string>& names);

}  // namespace retarget
