#pragma once
// Maya ASCII .anim files (animImportExport plug-in, `animVersion 1.1`).
//
//   animVersion 1.1;  mayaVersion 2026;  timeUnit ntscf;  linearUnit cm;  angularUnit deg;
//   startTime 1;  endTime 40;
//   anim joint1 0 1 0;                                <- node-only line: no curve follows
//   anim translate.translateX translateX joint2 0 1 0;
//   animData {
//     input time;  output linear;  weighted 0;  preInfinity constant;  postInfinity constant;
//     keys {
//       1 1.37 auto auto 1 0 0;                       <- time value in out tanLock wLock breakdown
//       3 2.42 fixed fixed 1 0 0 12.5 1 12.5 1;       <- + inAngle inWeight (if in is fixed)
//     }                                               <-   + outAngle outWeight (if out is fixed)
//   }
//
// Reading (read_anim): every statement of the header is accepted; `timeUnit` is one of game (15),
// film (24), pal (25), ntsc (30), show (48), palf (50), ntscf (60), millisec, sec, min, hour, or
// `<N>fps` (23.976fps, 29.97fps, 29.97df, 59.94fps, 120fps, ...); anything else is an error. An
// `anim` line not followed by `animData` (a node-only line, or a static attribute) adds no channel.
// Key lines have 7, 9 or 11 fields: 7 plus two (angle in degrees, weight) for each `fixed` tangent;
// a line whose count does not match its tangent types is rejected (a file written by a converter
// that left those fields out is reported, never guessed at). Tangent types: spline, linear, flat,
// step, stepnext, clamped, fixed, plateau, auto. Comments (`//` or `#` to the end of the line) and
// blank lines are skipped.
//
// Evaluation follows Maya's rules: the out tangent of a key shapes the segment after it and the in
// tangent of the next key the end of it. step holds the key's value up to the next key, stepnext
// takes the next key's value right after the key; otherwise the segment is a cubic: a Hermite
// curve in time with the two slopes (non-weighted curves), or a Bezier in (time, value) with
// control points one third of the tangent vectors away from the keys (weighted curves, the
// vectors' length given by the weights). Slopes: linear points at the neighbour key, flat is 0,
// fixed is tan(angle) in value per file time unit, spline is the slope between the two neighbours
// (at an end key, the slope to its one neighbour), clamped is spline but flat where a neighbour's
// value is within 0.05, plateau is spline but flat at end keys and extremes and where the spline
// would overshoot a neighbour, auto is flat at end keys and extremes and otherwise the spline
// slope limited to 3x the slope to either neighbour (no overshoot). Breakdown keys are evaluated
// like any other key. Outside the keys: constant, linear, cycle, cycleRelative, oscillate.
//
// A sequence read from .anim samples every curve at each integer frame from the earliest first key
// to the latest last key (times within 0.001 frame of an integer count as on it; fractional key
// times are fine). The frame rate is the timeUnit's; for sec/min/hour/millisec the samples are
// taken at ReadOptions::fps (or 30 per second). Channel names: the attribute's short name
// (`translateX`) when every curve read belongs to one node, otherwise `node.attribute`;
// ReadOptions::node keeps only that node's curves. Values are as written (no unit conversion).
//
// Writing (write_anim): one curve per channel on node WriteOptions::node, attribute = channel
// name, `input time; output unitless;`, keys at each frame index with linear tangents (so that
// reading back samples exactly the written values), timeUnit from the frame rate (15 game, 24
// film, 25 pal, 30 ntsc, 48 show, 50 palf, 60 ntscf, another integer N `Nfps`, else an error).

#include <iosfwd>
#include <string>
#include <vector>

#include "sequence/sequence.h"
#include "sequence/sequence_io.h"

namespace retarget {

enum class AnimTangent {
  kSpline,
  kLinear,
  kFlat,
  kStep,
  kStepNext,
  kClamped,
  kFixed,
  kPlateau,
  kAuto
};

struct AnimKey {
  double time = 0;  // in the file's time unit
  double value = 0;
  AnimTangent in = AnimTangent::kSpline, out = AnimTangent::kSpline;
  bool tangent_lock = true, weight_lock = false, breakdown = false;
  double in_angle = 0, in_weight = 1, out_angle = 0, out_weight = 1;  // fixed tangents: degrees
};

enum class AnimInfinity { kConstant, kLinear, kCycle, kCycleRelative, kOscillate };

struct AnimCurve {
  std::string node, attribute, attribute_path;  // joint2, translateX, translate.translateX
  std::string output = "unitless";              // linear, angular, unitless, time
  bool weighted = false;
  AnimInfinity pre = AnimInfinity::kConstant, post = AnimInfinity::kConstant;
  std::vector<AnimKey> keys;  // strictly increasing times, at least one
  int line = 0;               // line of its `anim` statement

  // Tangent vectors (x in time units > 0, y in value units) of each key, filled by prepare().
  std::vector<double> in_x, in_y, out_x, out_y;
  void prepare();                      // computes tangents by Maya's rules
  double evaluate(double time) const;  // requires prepare()
};

struct AnimFile {
  std::string time_unit = "film";
  double units_per_second = 24;    // time unit rate
  bool unit_is_frame_rate = true;  // false for sec, min, hour, millisec
  std::string linear_unit = "cm", angular_unit = "deg";
  std::vector<AnimCurve> curves;          // prepared
  std::vector<std::string> static_lines;  // `anim` lines without animData ("node" or "node.attr")
  int num_keys() const;
};

// Units per second of a Maya timeUnit name; 0 when the name is unknown.
double anim_time_unit_rate(const std::string& unit, bool* is_frame_rate = nullptr);
// The timeUnit for a frame rate: "ntsc" for 30, "120fps" for 120; "" when Maya has none.
std::string anim_time_unit_for_fps(double fps);

AnimFile parse_anim(const std::string& text, const std::string& file);
Sequence anim_to_sequence(const AnimFile& anim, const std::string& file,
                          const ReadOptions& options = {});
Sequence read_anim(const std::string& path, const ReadOptions& options = {});

// Throws InputError(file, 0, 0, ...) when the fps has no Maya timeUnit or a channel name cannot be
// a Maya attribute (letters, digits, '_', not starting with a digit).
void write_anim(const Sequence& sequence, std::ostream& out, const WriteOptions& options,
                const std::string& file);

}  // namespace retarget
