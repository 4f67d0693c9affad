#pragma once
// A linear per-output map from source curves to rig controls: the hand-made kind (Unreal's
// ARKit-to-MetaHuman mapping pose, a studio's table) that rigmap reads, and the learnt kind that
// `rigmap export-map` writes for the DCC or engine to run live.
//
//   control = offset + sum_k weight_k * source_k,   then clamped to [lower, upper]
//
// Formats (the same ones are read and written; docs/maps.md):
//   text  Unreal's mapping-pose dump (data/livelinkface/unreal_mapping.txt): an optional first
//         line naming the pose, then blocks: a source curve on its own line followed by
//         "control = weight" lines; blank lines separate blocks. The reserved block names
//         "(offset)", "(min)" and "(max)" hold each control's offset and clamp as
//         "control = value".
//   csv   a table with the header "source,control,weight"; a row whose source is "(offset)",
//         "(min)" or "(max)" gives that control's offset or clamp.
// Source names are matched to a take's channels by canonical name (sequence/channel_names.h);
// control names to the outputs exactly.

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

namespace retarget {

struct Model;

struct MapTerm {
  std::string source;  // a source curve, as the file spells it
  double weight = 0.0;
  int line = 0;  // where it was read (0: not read from a file)
};

struct MapOutput {
  std::string control;
  std::vector<MapTerm> terms;  // in file order
  double offset = 0.0;
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  int line = 0;  // the first line that names the control
};

struct LinearMap {
  std::string file;                // where it was read from ("" when built in memory)
  std::string pose;                // text format's optional first line ("Default")
  std::vector<MapOutput> outputs;  // in the order the controls first appear
};

enum class MapFormat { kText, kCsv, kMayaPy, kBlenderPy };

// "txt"/"text", "csv", "maya-py", "blender-py"; throws InputError naming `flag` otherwise.
MapFormat parse_map_format(const std::string& name, const std::string& flag = "--format");
// From a path's extension: .csv -> csv, .py -> throws (ambiguous), else text.
MapFormat map_format_for_path(const std::string& path);

// Reads a text or csv map (format from the extension, csv also by its header). Throws InputError
// with the file and line for a malformed line, a non-finite weight, a control named twice in a
// block, or a map with no terms.
LinearMap read_linear_map(const std::string& path);
LinearMap parse_linear_map(const std::string& text, const std::string& file, MapFormat format);

// The map bound to a source's channels (D) and a rig's outputs (n): weights D x n, offset, lower,
// upper 1 x n (an output the map does not name: 0 weights, 0 offset, no clamp). Sources and
// controls the map names but the take or rig lacks are listed in the unmatched_* fields; a map
// that matches no source curve, or no control, throws InputError naming the file.
struct BoundMap {
  Eigen::MatrixXd weights;
  Eigen::RowVectorXd offset, lower, upper;
  std::vector<std::string> unmatched_sources, unmatched_controls;
};
BoundMap bind_linear_map(const LinearMap& map, const std::vector<std::string>& input_channels,
                         const std::vector<std::string>& output_channels);

// What binding `map` leaves out, as warning lines ("FILE: 2 curves are not channels of the
// source: a, b"; "FILE: 1 controls are not outputs: c"; none when everything binds or the map is
// empty). Each front door shows them: the command line on stderr, a job's log, Python's
// warnings.
std::vector<std::string> unbound_map_warnings(const LinearMap& map,
                                              const std::vector<std::string>& input_channels,
                                              const std::vector<std::string>& output_channels);

// Writes text or csv (format kText or kCsv) so that read_linear_map gives the same map back
// (weights printed with 17 significant digits).
std::string format_linear_map(const LinearMap& map, MapFormat format);

// The learnt map of a fitted model where it is linear: a contract method with the linear kernel,
// a linear (ridge, sparse, prior) part of an `auto` model, input scaling folded into the weights,
// linear adjustments folded in and the model's clamp as the clamp. Throws InputError with the
// reason for a model whose map is not linear (kernel methods, SVR with a non-linear kernel).
LinearMap model_linear_map(const Model& model);

}  // namespace retarget
