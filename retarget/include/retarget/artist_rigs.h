#pragma once
// Generated "artist" target rigs: ground-truth mappings from ARKit coefficients to a character's
// controls, for measuring the whole suggest -> pose -> fit loop (tests/bench/bench_fidelity.cpp)
// on rigs the methods were not written for.
//
// generate_artist_rig(source_channels, seed) builds, from SplitMix64(seed), a rig of 8-16
// controls, each one of (chosen in a shuffled order, every kind at least once when it fits):
//   region    a sparse weighted sum of 1-3 ARKit curves of one face region (brows, eyes, jaw,
//             mouth, cheeks/nose; as unreal_mapping.txt maps each curve to a few controls),
//             through a response: clamped linear, saturating (1 - e^-k u) / (1 - e^-k),
//             smoothstep, or a power u^p, times a gain in [0.6, 1.2];
//   slider    two-sided (smile/frown, brow up/down, look left/right, jaw left/right):
//             resp(a u+) - resp(b u-), in [-1, 1];
//   combo     a combination term: resp(c x_a x_b), two curves of different regions or the jaw
//             with a mouth shape (as a corrective shape fires on jawOpen x funnel);
//   sided     a left and a right control from the same curves of each side, with different
//             weights per side (asymmetry up to +-40%) — counts as two controls;
//   dead      a control the artist never moves (0), or one held at a constant (an offset
//             slider), at most one of each.
// Curves are found by canonical name (retarget/channel_names.h), so Live Link Face takes,
// builtin:performance and ICT-style names all work; a term whose curves the source lacks is
// skipped. Deterministic in the seed and the channel names.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace retarget {

struct ArtistTerm {
  std::vector<int> inputs;      // source columns
  std::vector<double> weights;  // one per input (combo: a single product weight)
  bool product = false;         // combo: u = weights[0] * x_a * x_b
  int response = 0;             // 0 linear, 1 saturating, 2 smoothstep, 3 power
  double shape = 1.0;           // saturating k or power p
  double gain = 1.0;
};

struct ArtistControl {
  std::string name;
  std::string kind;               // region, slider, combo, sided, dead, constant
  std::vector<ArtistTerm> terms;  // control = sum of +terms[0] (- terms[1] for a slider)
  double constant = 0.0;          // dead: 0; constant: the held value
  // The face region its curves come from: brows, eyes, jaw, mouth, cheeks; "mixed" (a combo of
  // two regions) or "none" (dead, constant).
  std::string region;
};

struct ArtistRig {
  uint64_t seed = 0;
  std::vector<ArtistControl> controls;
  std::vector<std::string> names() const;
  // X: N x D in the columns of the source_channels the rig was generated for -> N x n.
  Eigen::MatrixXd evaluate(const Eigen::MatrixXd& X) const;
  // One line per control: "name kind: inputs...".
  std::string describe(const std::vector<std::string>& source_channels) const;
  // The brow controls (region "brows": what cross-talk measures, retarget/evaluation.h).
  std::vector<int> brow_controls() const;
  // Each control's range as a rig declares it: the least and greatest value its terms can give
  // (a term's response times its gain, from 0), and [0, 1] for a dead or constant control (an
  // offset slider).
  void ranges(std::vector<double>& min, std::vector<double>& max) const;
};

ArtistRig generate_artist_rig(const std::vector<std::string>& source_channels, uint64_t seed);

}  // namespace retarget
