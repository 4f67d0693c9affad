// The fidelity benchmark of the user's loop: suggest l frames (or take seeded random ones), pose
// them from a ground truth, fit, and score the frames nobody posed.
//
// Cases: every Live Link Face take in <data>/livelinkface/ x 6 generated artist rigs (seeds
// 1..6, retarget/artist_rigs.h), plus the built-in take with the built-in artist (seed 7) and
// with a generated rig (seed 8); and the mesh protocol of `rigmap eval` (rig/mesh_protocol.h:
// the truth is the rig-space solve of the transferred actor mesh): the ICT-FaceKit head solved
// onto itself for S07-001 and S88-001 (seeds 9, 10), onto rig/data/ict-character.rig.json for
// every take t (seed 11 + t), and the built-in actor onto itself for the built-in take and
// apfel (seeds 21, 22). Tuning half: odd seeds; held-out half: even seeds. Label counts 6, 8,
// 12, 15. Per run: RMSE and max error on the unlabelled valid frames, roughness of the result over
// the truth's (1 = as smooth as the truth), cross-talk (retarget/evaluation.h: brow outputs'
// movement over mouth-only frame pairs, lag 5 frames of the subsampled take), vertex error (mean mm
// over the face region, mesh cases, l = 8), fit + apply seconds. `auto` is given what a job or
// `retarget --rig` gives it: the rig's control ranges and the output channels' names. Pipelines
// (selection / method): today's loop (farthest + rls-lle-rbf), farthest, medoids, ted, coverage and
// random (one seeded draw per case) each with label-mean, rls-none-linear and auto; `--ablations`
// adds auto's variants on one selection (--ablation-selection, default medoids).
//
//   bench_fidelity [--data DIR] [--every N] [--mesh-every N] [--mesh-takes K]
//                  [--mesh-iterations N] [--no-mesh] [--mesh-only] [--ablations]
//                  [--old-ablations] [--ablation-selection NAME] [--smooth SECONDS]
// --every N keeps every Nth frame of each take for the artist rigs (default 4; --every 1 uses
// whole takes, about 4x longer); the mesh cases keep every --mesh-every th frame onto
// ict-character and every 2N-th onto the ICT and built-in heads themselves (default 24: the
// rig-space solve of each frame is the cost, about 1.5 cpu s for the 57-parameter ICT head),
// vertex errors on at most 48 frames of each; --mesh-takes K: the mesh cases of the first K
// takes only; --mesh-iterations: Gauss-Newton iterations of each frame's solve (default 50).
// --ablations: auto's clamps, prior and choice rules;
// --old-ablations: the earlier variants (margins, candidate families); --sparse-ablations: the
// sparse candidates' variants; --smoothing: auto + --smooth 0.05, 0.1 and the data-driven tau;
// --no-clean: without the clean-truth cases (seeds 31-42), --clean-sigma: their Gaussian (frames);
// --sparse-decision: the variants that decide auto's sparse defaults (penalty rule, sign, the
// rules for leaving ridge, group penalties by face region), --sparse-rules: those and more rules;
// --half tuning|held-out: that half's cases only; --only-ablation-selection: of the selections,
// only the ablations' (and today's loop); --variants A|B: only the variants whose name holds A or
// B. --cross-take: the neutral calibration across takes instead (run_cross_take below).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "bench_takes.h"
#include "retarget/artist_rigs.h"
#include "retarget/auto_method.h"
#include "retarget/evaluation.h"
#include "retarget/evaluation_inputs.h"
#include "retarget/metrics.h"
#include "retarget/model.h"
#include "retarget/neutral.h"
#include "retarget/smoothing.h"
#include "retarget/suggest.h"
#include "retarget/suggest_strategies.h"
#include "rig/bind.h"
#include "rig/builtin.h"
#include "rig/builtin_performance.h"
#include "rig/mesh_protocol.h"
#include "rig/rig.h"
#include "sequence/sequence_io.h"

namespace {

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

struct Case {
  std::string name;
  uint64_t seed = 0;
  retarget::Sequence source;
  Eigen::MatrixXd truth;  // N x n
  double truth_roughness = 0;
  // What a job or `retarget --rig` tells auto: the outputs' names and the rig's ranges.
  std::vector<std::string> outputs;
  std::vector<double> rig_min, rig_max;
  // Cross-talk: the qualifying source pairs and the brow outputs (none: not measured).
  std::vector<int> brow_outputs;
  std::vector<std::pair<int, int>> pairs;
  double truth_crosstalk = 0;
  std::shared_ptr<const rig::MeshProtocol> mesh;  // mesh cases
  // A clean-truth case: the truth is the rig on the take smoothed by a zero-phase Gaussian, the
  // input the take as recorded (the tracker's jitter is in the input only).
  bool clean = false;
};

bool has_crosstalk(const Case& c) { return !c.brow_outputs.empty() && !c.pairs.empty(); }

struct Run {
  double rmse = 0, max_error = 0, rough_ratio = 0, seconds = 0, crosstalk = 0, vertex_mm = 0;
};

using Fitter =
    std::function<Eigen::MatrixXd(const Case&, const std::vector<int>&, const Eigen::MatrixXd&)>;

struct Pipeline {
  std::string selection;  // strategy name or "random"
  std::string method;
  Fitter fit;
};

Eigen::MatrixXd fit_contract(const Case& c, const std::vector<int>& rows, const Eigen::MatrixXd& Y,
                             const std::string& name) {
  const retarget::Model m =
      retarget::fit(c.source.values, rows, Y, retarget::parse_method(name), c.source.valid);
  Eigen::MatrixXd F = m.apply(c.source.values);
  retarget::fill_invalid_rows(F, c.source.valid);
  return F;
}

Eigen::MatrixXd fit_auto(const Case& c, const std::vector<int>& rows, const Eigen::MatrixXd& Y,
                         retarget::AutoOptions o, double smooth) {
  o.output_names = c.outputs;
  o.rig_min = c.rig_min;
  o.rig_max = c.rig_max;
  const retarget::Model m =
      retarget::fit_auto(c.source.values, rows, Y, c.source.valid, o, nullptr, c.source.channels);
  Eigen::MatrixXd F = m.apply(c.source.values);
  retarget::fill_invalid_rows(F, c.source.valid);
  if (smooth < 0) {  // data-driven: the time constant from the result's own noise
    smooth = retarget::noise_time_constant(F, c.source.fps, c.source.frames, c.source.valid);
  }
  if (smooth > 0) {
    retarget::SmoothOptions so;
    so.seconds = smooth;
    F = retarget::smooth_track(F, c.source.fps, so, c.source.frames);
  }
  return F;
}

// A zero-phase Gaussian smoother (sigma in frames, cut at 3 sigma) over the valid frames; the
// weights are renormalized where frames are invalid or the take ends. Not the RTS smoother of
// --smooth, so that the clean truth is not the smoother's own output.
Eigen::MatrixXd gaussian_smooth(const retarget::Sequence& s, double sigma) {
  const long N = s.num_frames(), h = static_cast<long>(std::ceil(3 * sigma));
  Eigen::MatrixXd out = s.values;
  for (long t = 0; t < N; ++t) {
    if (!s.is_valid(static_cast<int>(t))) continue;
    Eigen::RowVectorXd sum = Eigen::RowVectorXd::Zero(s.values.cols());
    double wsum = 0;
    for (long k = std::max(0L, t - h); k <= std::min(N - 1, t + h); ++k) {
      if (!s.is_valid(static_cast<int>(k))) continue;
      const double w = std::exp(-0.5 * (k - t) * (k - t) / (sigma * sigma));
      sum += w * s.values.row(k);
      wsum += w;
    }
    out.row(t) = sum / wsum;
  }
  return out;
}

// The take's noise: the RMS over channels and valid frames of its high-frequency residual (the
// take minus its Gaussian-smoothed self).
double noise_rms(const retarget::Sequence& s, const Eigen::MatrixXd& smoothed) {
  double sum = 0;
  long count = 0;
  for (int t = 0; t < s.num_frames(); ++t) {
    if (!s.is_valid(t)) continue;
    sum += (s.values.row(t) - smoothed.row(t)).squaredNorm();
    count += s.values.cols();
  }
  return count ? std::sqrt(sum / static_cast<double>(count)) : 0.0;
}

std::vector<int> select_rows(const Case& c, const std::string& selection, int l) {
  if (selection == "random") {
    std::vector<int> r =
        retarget::random_label_rows(c.source.num_frames(), c.source.valid, 1000 + c.seed);
    r.resize(static_cast<size_t>(l));
    return r;
  }
  retarget::SuggestOptions o;
  const size_t at = selection.find('@');  // "ted@MU": another ted_mu
  o.strategy = retarget::parse_strategy(selection.substr(0, at));
  if (at != std::string::npos) o.ted_mu = std::atof(selection.c_str() + at + 1);
  return retarget::suggest_frames(c.source.values, l, c.source.valid, {}, o);
}

Run score(const Case& c, const std::vector<int>& rows, const Eigen::MatrixXd& F, double seconds,
          bool vertices) {
  std::vector<uint8_t> labelled(static_cast<size_t>(c.source.num_frames()), 0);
  for (int r : rows) labelled[static_cast<size_t>(r)] = 1;
  std::vector<int> unl;
  for (int i = 0; i < c.source.num_frames(); ++i) {
    if (c.source.is_valid(i) && !labelled[static_cast<size_t>(i)]) unl.push_back(i);
  }
  const retarget::ErrorStats e = retarget::compare_rows(F, c.truth, unl);
  Run r;
  r.rmse = e.rmse;
  r.max_error = e.max_abs;
  r.rough_ratio =
      retarget::roughness(F, c.source.valid, c.source.frames) / std::max(1e-12, c.truth_roughness);
  r.seconds = seconds;
  if (has_crosstalk(c)) r.crosstalk = retarget::crosstalk(F, c.pairs, c.brow_outputs);
  if (vertices && c.mesh) r.vertex_mm = c.mesh->vertex_errors(F, unl).mean_mm;
  return r;
}

// Cross-talk as `rigmap eval` measures it, on the case's source.
void set_crosstalk(Case& c, std::vector<int> brow_outputs) {
  retarget::CrosstalkOptions o;
  o.mouth_columns = retarget::mouth_or_brow_channels(c.source.channels, false);
  o.brow_columns = retarget::mouth_or_brow_channels(c.source.channels, true);
  o.brow_outputs = brow_outputs;
  c.brow_outputs = std::move(brow_outputs);
  c.pairs = retarget::crosstalk_pairs(c.source.values, o, c.source.valid, c.source.frames);
  c.truth_crosstalk = retarget::crosstalk(c.truth, c.pairs, c.brow_outputs);
}

void set_rig_ranges(Case& c, const rig::Rig& rig) {
  const rig::ChannelRanges r = rig::channel_ranges(rig, c.outputs);
  c.rig_min = r.min;
  c.rig_max = r.max;
}

Case make_case(const std::string& name, uint64_t seed, retarget::Sequence src, int every) {
  src = bench::every_nth(src, every);
  if (src.valid.empty()) src.valid.assign(static_cast<size_t>(src.num_frames()), 1);
  Case c;
  c.name = name;
  c.seed = seed;
  c.source = std::move(src);
  return c;
}

void add_artist_truth(Case& c, const retarget::ArtistRig& rig) {
  c.truth = rig.evaluate(c.source.values);
  c.outputs = rig.names();
  rig.ranges(c.rig_min, c.rig_max);
  set_crosstalk(c, rig.brow_controls());
}

// The mesh protocol of `rigmap eval` on every `every`th frame of `take`.
Case mesh_case(const std::string& name, uint64_t seed, const retarget::Sequence& take, int every,
               const rig::Rig& actor, const rig::Rig& character, int iterations) {
  const double t0 = now();
  Case c = make_case(name, seed, take, every);
  rig::MeshProtocolOptions o;
  o.vertex_every = std::max(1, (c.source.num_valid() + 47) / 48);
  o.solve.max_iterations = iterations;
  o.progress = [&](int done) {
    if (done % 16 == 0)
      std::fprintf(stderr, "  %s: %d frames at %.1f s\n", name.c_str(), done, now() - t0);
  };
  auto protocol = std::make_shared<rig::MeshProtocol>(
      actor, character, rig::actor_parameters(actor, c.source, name), c.source.valid, o);
  c.truth = protocol->truth();
  c.outputs = character.parameter_names();
  set_rig_ranges(c, character);
  set_crosstalk(c, rig::brow_parameters(character));
  c.mesh = std::move(protocol);
  const rig::VertexErrors floor = c.mesh->fit_floor();
  std::fprintf(stderr, "%s: %d frames solved in %.1f s; fit floor %.3f mm mean, %.3f max\n",
               name.c_str(), c.source.num_frames(), now() - t0, floor.mean_mm, floor.max_mm);
  return c;
}

// --cross-take: fit on one take of an actor, score another take of the same actor through the
// same hidden rig (generated artist rigs, seeds 1..6; odd = tuning, even = held-out), with and
// without neutral calibration (retarget/neutral.h). Two inputs: the takes as recorded (their
// neutral difference is whatever the sessions had; the truth is the rig on the recorded values,
// so calibration is scored against a truth that counts any neutral difference as expression),
// and each take with its own tracker drift (per channel of the [0,1] curves, uniform in +-drift,
// SplitMix64(seed, take), the recorded value plus the drift clamped to [0,1] as a tracker
// clips; the truth is the rig on the recorded values). Labels: medoids on the fit take, l = 6, 8,
// 12, 15. Scored on every valid frame of the other take; the same-take rows apply the model to
// its own take with and without calibration (unlabelled valid frames).
struct TakePair {
  std::string fit, score;
};

retarget::Sequence with_drift(const retarget::Sequence& s, double drift, uint64_t seed) {
  retarget::Sequence out = s;
  if (drift <= 0) return out;
  retarget::SplitMix64 rng(seed);
  for (long j = 0; j < s.values.cols(); ++j) {
    const double u = static_cast<double>(rng.next() >> 11) * 0x1.0p-53;  // [0, 1)
    const bool unit = s.values.col(j).minCoeff() >= 0 && s.values.col(j).maxCoeff() <= 1;
    if (!unit) continue;  // head and eye angles: no drift
    const double d = drift * (2 * u - 1);
    for (long i = 0; i < s.values.rows(); ++i) {
      if (s.is_valid(static_cast<int>(i)))
        out.values(i, j) = std::clamp(s.values(i, j) + d, 0.0, 1.0);
    }
  }
  return out;
}

Eigen::MatrixXd clamp_unit(const Eigen::MatrixXd& X, const Eigen::MatrixXd& reference) {
  Eigen::MatrixXd out = X;
  for (long j = 0; j < X.cols(); ++j) {
    if (reference.col(j).minCoeff() < 0 || reference.col(j).maxCoeff() > 1) continue;
    out.col(j) = out.col(j).cwiseMax(0.0).cwiseMin(1.0);
  }
  return out;
}

int run_cross_take(const std::string& data, int every, int only_half) {
  const double t_start = now();
  const std::vector<TakePair> pairs = {{"alex_rom_3", "alex_rom_4"},
                                       {"alex_rom_4", "alex_rom_3"},
                                       {"S07-001", "S88-001"},
                                       {"S88-001", "S07-001"}};
  const std::vector<int> label_counts = {6, 8, 12, 15};
  const std::vector<double> drifts = {0.0, 0.03};
  const std::vector<std::string> methods = {"auto", "rls-none-linear", "rls-lle-rbf"};
  // The calibrations: how the other take's inputs are moved before the model runs: off, the
  // first valid frame of each take as its neutral (a frame that is not a rest pose), or
  // estimate_neutral with these constants (the resting share, the quantile), clamped to [0,1]
  // or not.
  struct Calibration {
    std::string name;
    bool first_frame = false;
    retarget::NeutralOptions options;
    bool clamp = false;
    bool off = false;
  };
  auto estimated = [](double share, double quantile, bool clamp) {
    Calibration c;
    char name[96];
    std::snprintf(name, sizeof name, "auto: quantile %.2f of the %.0f%% least active%s", quantile,
                  100 * share, clamp ? ", clamped to [0,1]" : "");
    c.name = name;
    c.options.rest_fraction = share;
    c.options.quantile = quantile;
    c.clamp = clamp;
    return c;
  };
  std::vector<Calibration> calibrations(1);
  calibrations[0].name = "off";
  calibrations[0].off = true;
  for (const auto& [share, quantile] : std::vector<std::pair<double, double>>{
           {0.1, 0.5}, {0.1, 0.25}, {0.1, 0.05}, {0.1, 0.0}, {1.0, 0.02}}) {
    calibrations.push_back(estimated(share, quantile, false));
  }
  calibrations.push_back(estimated(0.1, 0.05, true));
  calibrations.push_back({});
  calibrations.back().name = "first valid frame";
  calibrations.back().first_frame = true;
  auto neutral_of = [](const Calibration& c, const Eigen::MatrixXd& X,
                       const retarget::Sequence& take) -> Eigen::RowVectorXd {
    if (c.first_frame) {
      for (int i = 0; i < take.num_frames(); ++i) {
        if (take.is_valid(i)) return X.row(i);
      }
    }
    return retarget::estimate_neutral(X, take.valid, c.options);
  };
  auto calibrated = [&](const Calibration& c, const Eigen::MatrixXd& X,
                        const retarget::Sequence& take, const Eigen::RowVectorXd& fit_neutral) {
    if (c.off) return X;
    const Eigen::MatrixXd out = retarget::calibrate(X, neutral_of(c, X, take), fit_neutral);
    return c.clamp ? clamp_unit(out, X) : out;
  };
  struct Row {
    double rmse[4] = {0, 0, 0, 0};
  };
  // results[drift][half][method][calibration] summed over cases; ratio to off at l = 8; same take.
  const size_t D = drifts.size(), M = methods.size(), C = calibrations.size();
  std::vector<Row> sum(D * 2 * M * C), same(D * 2 * M * 2);
  std::vector<double> ratio8(D * 2 * M * C, 0.0), worst8(D * 2 * M * C, 0.0);
  std::vector<int> count(D * 2, 0);
  double same_max_diff = 0;
  auto at = [&](size_t d, size_t h, size_t m, size_t c) { return ((d * 2 + h) * M + m) * C + c; };
  for (const TakePair& pair : pairs) {
    const std::string fit_path = data + "/livelinkface/" + pair.fit + ".csv";
    const std::string score_path = data + "/livelinkface/" + pair.score + ".csv";
    if (!std::filesystem::exists(fit_path) || !std::filesystem::exists(score_path)) {
      std::printf("skipping %s -> %s (missing)\n", pair.fit.c_str(), pair.score.c_str());
      continue;
    }
    const retarget::Sequence fit_take = retarget::read_sequence(fit_path);
    const retarget::Sequence score_take = retarget::read_sequence(score_path);
    if (fit_take.channels != score_take.channels) {
      std::printf("skipping %s -> %s (other channels)\n", pair.fit.c_str(), pair.score.c_str());
      continue;
    }
    for (uint64_t seed = 1; seed <= 6; ++seed) {
      const size_t h = seed % 2 == 1 ? 0 : 1;
      if (only_half >= 0 && static_cast<int>(h) != only_half) continue;
      const retarget::ArtistRig rig = retarget::generate_artist_rig(fit_take.channels, seed);
      std::vector<double> rig_min, rig_max;
      rig.ranges(rig_min, rig_max);
      for (size_t d = 0; d < D; ++d) {
        Case a = make_case(pair.fit, seed, with_drift(fit_take, drifts[d], 100 * seed + 1), every);
        Case b =
            make_case(pair.score, seed, with_drift(score_take, drifts[d], 100 * seed + 2), every);
        a.truth = rig.evaluate(make_case("", 0, fit_take, every).source.values);
        b.truth = rig.evaluate(make_case("", 0, score_take, every).source.values);
        std::vector<Eigen::RowVectorXd> fit_neutral;
        for (const Calibration& cal : calibrations) {
          fit_neutral.push_back(neutral_of(cal, a.source.values, a.source));
        }
        ++count[d * 2 + h];
        std::vector<int> b_rows;
        for (int i = 0; i < b.source.num_frames(); ++i) {
          if (b.source.is_valid(i)) b_rows.push_back(i);
        }
        const std::vector<int> rows15 = select_rows(a, "medoids", 15);
        for (size_t li = 0; li < label_counts.size(); ++li) {
          const int l = label_counts[li];
          const std::vector<int> rows(rows15.begin(), rows15.begin() + l);
          Eigen::MatrixXd Y(l, a.truth.cols());
          for (int i = 0; i < l; ++i) Y.row(i) = a.truth.row(rows[static_cast<size_t>(i)]);
          for (size_t m = 0; m < M; ++m) {
            retarget::Model model;
            if (methods[m] == "auto") {
              retarget::AutoOptions o;
              o.output_names = rig.names();
              o.rig_min = rig_min;
              o.rig_max = rig_max;
              model = retarget::fit_auto(a.source.values, rows, Y, a.source.valid, o, nullptr,
                                         a.source.channels);
            } else {
              model = retarget::fit(a.source.values, rows, Y, retarget::parse_method(methods[m]),
                                    a.source.valid);
            }
            double off8 = 0;
            for (size_t c = 0; c < C; ++c) {
              const Eigen::MatrixXd X =
                  calibrated(calibrations[c], b.source.values, b.source, fit_neutral[c]);
              Eigen::MatrixXd F = model.apply(X);
              retarget::fill_invalid_rows(F, b.source.valid);
              const double e = retarget::compare_rows(F, b.truth, b_rows).rmse;
              sum[at(d, h, m, c)].rmse[li] += e;
              if (l == 8) {
                if (c == 0) off8 = e;
                ratio8[at(d, h, m, c)] += e / off8;
                worst8[at(d, h, m, c)] = std::max(worst8[at(d, h, m, c)], e / off8);
              }
            }
            // The same take, calibration off and auto (onto its own neutral).
            std::vector<uint8_t> labelled(static_cast<size_t>(a.source.num_frames()), 0);
            for (int r : rows) labelled[static_cast<size_t>(r)] = 1;
            std::vector<int> unl;
            for (int i = 0; i < a.source.num_frames(); ++i) {
              if (a.source.is_valid(i) && !labelled[static_cast<size_t>(i)]) unl.push_back(i);
            }
            Eigen::MatrixXd F0 = model.apply(a.source.values);
            Eigen::MatrixXd F1 = model.apply(retarget::calibrate(
                a.source.values, retarget::estimate_neutral(a.source.values, a.source.valid),
                retarget::estimate_neutral(a.source.values, a.source.valid)));
            same_max_diff = std::max(same_max_diff, (F1 - F0).cwiseAbs().maxCoeff());
            same[((d * 2 + h) * M + m) * 2 + 0].rmse[li] +=
                retarget::compare_rows(F0, a.truth, unl).rmse;
            same[((d * 2 + h) * M + m) * 2 + 1].rmse[li] +=
                retarget::compare_rows(F1, a.truth, unl).rmse;
          }
        }
        std::fprintf(stderr, "%s -> %s seed %llu drift %.2f done at %.0f s\n", pair.fit.c_str(),
                     pair.score.c_str(), static_cast<unsigned long long>(seed), drifts[d],
                     now() - t_start);
      }
    }
  }
  for (size_t h = 0; h < 2; ++h) {
    for (size_t d = 0; d < D; ++d) {
      const int k = count[d * 2 + h];
      if (k == 0) continue;
      std::printf("\n%s half (%s seeds), %s: %d cases; mean RMSE over cases\n",
                  h == 0 ? "TUNING" : "HELD-OUT", h == 0 ? "odd" : "even",
                  drifts[d] > 0 ? "each take with its own drift (+-0.03 per curve)"
                                : "the takes as recorded",
                  k);
      std::printf(
          "| take | method | neutral | RMSE l=6 | l=8 | l=12 | l=15 | vs off l=8: mean | worst "
          "|\n|---|---|---|---|---|---|---|---|---|\n");
      for (size_t m = 0; m < M; ++m) {
        for (size_t c = 0; c < C; ++c) {
          const Row& r = sum[at(d, h, m, c)];
          std::printf("| other | %s | %s | %.4f | %.4f | %.4f | %.4f | %.3f | %.3f |\n",
                      methods[m].c_str(), calibrations[c].name.c_str(), r.rmse[0] / k,
                      r.rmse[1] / k, r.rmse[2] / k, r.rmse[3] / k, ratio8[at(d, h, m, c)] / k,
                      worst8[at(d, h, m, c)]);
        }
        for (size_t c = 0; c < 2; ++c) {
          const Row& r = same[((d * 2 + h) * M + m) * 2 + c];
          std::printf("| same | %s | %s | %.4f | %.4f | %.4f | %.4f | | |\n", methods[m].c_str(),
                      c == 0 ? "off" : "auto", r.rmse[0] / k, r.rmse[1] / k, r.rmse[2] / k,
                      r.rmse[3] / k);
        }
      }
    }
  }
  std::printf(
      "\nsame take, calibration onto its own neutral: largest |difference| of any output %.3g; "
      "total %.0f s%s\n",
      same_max_diff, now() - t_start, every > 1 ? " (takes subsampled)" : "");
  return 0;
}
}  // namespace

int main(int argc, char** argv) {
  std::string data = RIGMAP_SHARED_DATA;
  int every = 4, mesh_every = 24, mesh_iterations = 50, mesh_takes = 6;
  bool mesh_only = false;
  bool ablations = false, old_ablations = false, mesh = true;
  std::string ablation_selection = "medoids";
  double smooth = 0;
  bool sparse_ablations = false, smoothing = false, clean = true;
  double clean_sigma = 2.0;  // frames of the take as recorded
  bool sparse_decision = false, sparse_rules = false, only_ablation_selection = false;
  std::string only_variants;  // --variants A|B: the variants whose name holds A or B
  int only_half = -1;         // 0 tuning (odd seeds), 1 held-out (even seeds)
  bool cross_take = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--data" && i + 1 < argc)
      data = argv[++i];
    else if (a == "--every" && i + 1 < argc)
      every = std::atoi(argv[++i]);
    else if (a == "--mesh-every" && i + 1 < argc)
      mesh_every = std::atoi(argv[++i]);
    else if (a == "--no-mesh")
      mesh = false;
    else if (a == "--mesh-only")
      mesh_only = true;
    else if (a == "--mesh-iterations" && i + 1 < argc)
      mesh_iterations = std::atoi(argv[++i]);
    else if (a == "--mesh-takes" && i + 1 < argc)
      mesh_takes = std::atoi(argv[++i]);
    else if (a == "--ablations")
      ablations = true;
    else if (a == "--old-ablations")
      old_ablations = true;
    else if (a == "--ablation-selection" && i + 1 < argc)
      ablation_selection = argv[++i];
    else if (a == "--smooth" && i + 1 < argc)
      smooth = std::atof(argv[++i]);
    else if (a == "--sparse-ablations")
      sparse_ablations = true;
    else if (a == "--smoothing")
      smoothing = true;
    else if (a == "--no-clean")
      clean = false;
    else if (a == "--clean-sigma" && i + 1 < argc)
      clean_sigma = std::atof(argv[++i]);
    else if (a == "--sparse-decision")
      sparse_decision = true;
    else if (a == "--sparse-rules")
      sparse_rules = true;
    else if (a == "--only-ablation-selection")
      only_ablation_selection = true;
    else if (a == "--variants" && i + 1 < argc)
      only_variants = argv[++i];
    else if (a == "--cross-take")
      cross_take = true;
    else if (a == "--half" && i + 1 < argc && std::string(argv[i + 1]) == "tuning" && ++i)
      only_half = 0;
    else if (a == "--half" && i + 1 < argc && std::string(argv[i + 1]) == "held-out" && ++i)
      only_half = 1;
    else {
      std::fprintf(stderr,
                   "usage: bench_fidelity [--data DIR] [--every N] [--mesh-every N] "
                   "[--mesh-takes K] [--mesh-iterations N] [--no-mesh] [--mesh-only] "
                   "[--ablations] [--old-ablations] [--ablation-selection NAME] "
                   "[--smooth SECONDS] [--sparse-ablations] [--smoothing] [--no-clean] "
                   "[--clean-sigma FRAMES] [--sparse-decision] [--sparse-rules] "
                   "[--half tuning|held-out] [--only-ablation-selection] [--variants TEXT] "
                   "[--cross-take]\n");
      return 2;
    }
  }
  if (cross_take) return run_cross_take(data, every, only_half);
  const double t_start = now();
  std::vector<Case> cases;
  const std::vector<std::string> takes = {"S07-001",    "S88-001", "alex_rom_3",
                                          "alex_rom_4", "apfel",   "facial"};
  for (size_t t = 0; t < (mesh_only ? 0 : takes.size()); ++t) {
    const std::string& take = takes[t];
    const std::string path = data + "/livelinkface/" + take + ".csv";
    if (!std::filesystem::exists(path)) {
      std::printf("skipping %s (missing)\n", path.c_str());
      continue;
    }
    const retarget::Sequence src = retarget::read_sequence(path);
    for (uint64_t seed = 1; seed <= 6; ++seed) {
      Case c = make_case(take, seed, src, every);
      add_artist_truth(c, retarget::generate_artist_rig(c.source.channels, seed));
      cases.push_back(std::move(c));
    }
    if (!clean) continue;
    // Clean truths: two rigs per take (one odd seed, one even), evaluated on the take smoothed
    // at its recorded rate, then subsampled like the input.
    retarget::Sequence smoothed = src;
    smoothed.values = gaussian_smooth(src, clean_sigma);
    const double noise = noise_rms(src, smoothed.values);
    const double tau = retarget::noise_time_constant(src.values, src.fps, src.frames, src.valid);
    std::printf(
        "clean truth of %s: Gaussian sigma %.1f frames at %.0f fps; noise (RMS of the "
        "take minus its smoothed self) %.4f; data-driven tau of the take %.3f s\n",
        take.c_str(), clean_sigma, src.fps, noise, tau);
    for (uint64_t seed = 31 + 2 * t; seed <= 32 + 2 * t; ++seed) {
      Case c = make_case(take + " clean", seed, src, every);
      const Case sm = make_case(take, seed, smoothed, every);
      const retarget::ArtistRig rig = retarget::generate_artist_rig(c.source.channels, seed);
      c.truth = rig.evaluate(sm.source.values);
      c.outputs = rig.names();
      rig.ranges(c.rig_min, c.rig_max);
      set_crosstalk(c, rig.brow_controls());
      c.clean = true;
      cases.push_back(std::move(c));
    }
  }
  const retarget::Sequence perf = rig::builtin_performance();
  if (!mesh_only) {
    Case a = make_case("builtin", 7, perf, 1);
    const retarget::Sequence posed = rig::builtin_artist_pose(perf);
    a.truth = posed.values;
    a.outputs = posed.channels;
    set_rig_ranges(a, rig::builtin_character());
    set_crosstalk(a, retarget::mouth_or_brow_channels(a.outputs, true));
    cases.push_back(std::move(a));
    Case g = make_case("builtin", 8, perf, 1);
    add_artist_truth(g, retarget::generate_artist_rig(perf.channels, 8));
    cases.push_back(std::move(g));
  }
  if (mesh) {
    // The mesh protocol: each rig loaded once.
    rig::LoadOptions load;
    load.data_root = data;
    const double t0 = now();
    const std::string ict_dir = data + "/ict-facekit";
    const std::string ict_character =
        std::string(RIGMAP_SOURCE_DIR) + "/rig/data/ict-character.rig.json";
    if (std::filesystem::exists(ict_dir)) {
      const rig::Rig ict = rig::load_rig(ict_dir, load);
      const rig::Rig character = rig::load_rig(ict_character, load);
      std::fprintf(stderr, "ICT rigs loaded in %.1f s\n", now() - t0);
      // The ICT head solved onto itself (57 parameters: about 1.5 cpu s a frame) on two takes;
      // ict-character (8 controls: about 0.1 s) on every take.
      for (size_t t = 0; t < takes.size() && static_cast<int>(t) < mesh_takes; ++t) {
        const std::string path = data + "/livelinkface/" + takes[t] + ".csv";
        if (!std::filesystem::exists(path)) continue;
        const retarget::Sequence src = retarget::read_sequence(path);
        if (t < 2) {
          cases.push_back(mesh_case(takes[t] + " on ICT", 9 + t, src, 2 * mesh_every, ict, ict,
                                    mesh_iterations));
        }
        cases.push_back(mesh_case(takes[t] + " on ict-character", 11 + t, src, mesh_every, ict,
                                  character, mesh_iterations));
      }
    } else {
      std::printf("skipping the ICT mesh cases (%s missing)\n", ict_dir.c_str());
    }
    // The built-in actor solved onto itself (43 parameters): the built-in take whole, and apfel.
    const rig::Rig actor = rig::builtin_actor();
    cases.push_back(
        mesh_case("builtin on builtin:actor", 21, perf, 1, actor, actor, mesh_iterations));
    const std::string apfel = data + "/livelinkface/apfel.csv";
    if (std::filesystem::exists(apfel) && mesh_takes > 0) {
      cases.push_back(mesh_case("apfel on builtin:actor", 22, retarget::read_sequence(apfel),
                                2 * mesh_every, actor, actor, mesh_iterations));
    }
    std::fprintf(stderr, "mesh cases ready at %.0f s\n", now() - t_start);
  }
  if (only_half >= 0) {
    std::vector<Case> kept;
    for (Case& c : cases) {
      if (static_cast<int>(c.seed % 2) == (only_half == 0 ? 1 : 0)) kept.push_back(std::move(c));
    }
    cases = std::move(kept);
  }
  for (Case& c : cases) {
    c.truth_roughness = retarget::roughness(c.truth, c.source.valid, c.source.frames);
  }

  std::vector<Pipeline> pipes;
  pipes.push_back({"farthest", "rls-lle-rbf (today)",
                   [](const Case& c, const std::vector<int>& r, const Eigen::MatrixXd& Y) {
                     return fit_contract(c, r, Y, "rls-lle-rbf");
                   }});
  const retarget::AutoOptions base;
  for (const std::string sel : {"farthest", "medoids", "ted", "coverage", "random"}) {
    if (only_ablation_selection && sel != ablation_selection) continue;
    pipes.push_back(
        {sel, "label-mean", [](const Case& c, const std::vector<int>&, const Eigen::MatrixXd& Y) {
           const Eigen::RowVectorXd m = Y.colwise().mean();
           return Eigen::MatrixXd(m.replicate(c.source.num_frames(), 1));
         }});
    pipes.push_back({sel, "rls-none-linear",
                     [](const Case& c, const std::vector<int>& r, const Eigen::MatrixXd& Y) {
                       return fit_contract(c, r, Y, "rls-none-linear");
                     }});
    pipes.push_back(
        {sel, "auto", [base](const Case& c, const std::vector<int>& r, const Eigen::MatrixXd& Y) {
           return fit_auto(c, r, Y, base, 0);
         }});
  }
  if (smooth > 0) {
    pipes.push_back(
        {ablation_selection, "auto + smooth",
         [base, smooth](const Case& c, const std::vector<int>& r, const Eigen::MatrixXd& Y) {
           return fit_auto(c, r, Y, base, smooth);
         }});
  }
  if (smoothing) {
    for (double sm : {0.05, 0.1, -1.0}) {
      const std::string name = sm < 0 ? "auto + smooth (data-driven tau)"
                                      : "auto + smooth " + std::to_string(sm).substr(0, 4);
      pipes.push_back(
          {ablation_selection, name,
           [base, sm](const Case& c, const std::vector<int>& r, const Eigen::MatrixXd& Y) {
             return fit_auto(c, r, Y, base, sm);
           }});
    }
  }
  std::vector<std::pair<std::string, retarget::AutoOptions>> vars;
  // A variant of the default, changing what its name says.
  auto add_variant = [&](const std::string& n,
                         const std::function<void(retarget::AutoOptions&)>& f) {
    retarget::AutoOptions o;
    f(o);
    vars.push_back({n, o});
  };
  if (sparse_ablations) {
    auto& add = add_variant;
    add("auto without sparse (the previous default)",
        [](retarget::AutoOptions& o) { o.sparse_raw = o.sparse_scaled = false; });
    add("auto, sparse margin 0", [](retarget::AutoOptions& o) { o.sparse_switch_margin = 0; });
    add("auto, sparse margin 0.2", [](retarget::AutoOptions& o) { o.sparse_switch_margin = 0.2; });
    add("auto, sparse margin 0, no 1-SE", [](retarget::AutoOptions& o) {
      o.sparse_switch_margin = 0;
      o.sparse_switch_se = 0;
    });
    add("auto, sparse lasso only", [](retarget::AutoOptions& o) { o.sparse_l1_ratios = {1.0}; });
    add("auto, sparse elastic net only",
        [](retarget::AutoOptions& o) { o.sparse_l1_ratios = {0.5}; });
    add("auto, sparse raw only", [](retarget::AutoOptions& o) { o.sparse_scaled = false; });
    add("auto, sparse scaled only", [](retarget::AutoOptions& o) { o.sparse_raw = false; });
    add("auto, sparse penalty by least LOO (no 1-SE)",
        [](retarget::AutoOptions& o) { o.sparse_se = 0; });
    add("auto, sparse centred at the prior too",
        [](retarget::AutoOptions& o) { o.sparse_prior = true; });
    add("auto, sparse signed (no non-negativity)",
        [](retarget::AutoOptions& o) { o.sparse_nonnegative = false; });
    add("lasso alone (raw, LOO penalty, rig's clamp)", [](retarget::AutoOptions& o) {
      o.prior = false;
      o.sparse_scaled = false;
      o.sparse_l1_ratios = {1.0};
      o.sparse_switch_margin = -1e300;
      o.sparse_switch_se = 0;
    });
  }
  // The sparse rules spelled out, whatever the defaults: the penalty's standard-error rule, the
  // switch's, the disagreement cap (< 0 off), non-negativity, group penalties by region.
  auto add_rule = [&](const std::string& n, double penalty_se, double switch_se,
                      double disagreement, bool nonnegative, std::vector<double> group_ratios) {
    add_variant(n, [=](retarget::AutoOptions& o) {
      o.sparse_se = penalty_se;
      o.sparse_switch_se = switch_se;
      o.sparse_max_disagreement = disagreement;
      o.sparse_nonnegative = nonnegative;
      o.sparse_group_l1_ratios = group_ratios;
    });
  };
  if (sparse_decision || sparse_rules) {
    add_variant("auto without sparse (the previous default)",
                [](retarget::AutoOptions& o) { o.sparse_raw = o.sparse_scaled = false; });
    add_rule("auto, sparse 1-SE penalty, 1-SE switch (the earlier sparse default)", 1, 1, -1, true,
             {});
    add_rule("auto, sparse least-LOO penalty, 1-SE switch", 0, 1, -1, true, {});
    add_rule("auto, sparse 1-SE penalty, 3-SE switch", 1, 3, -1, true, {});
    add_rule("auto, sparse least-LOO penalty, 2.5-SE switch", 0, 2.5, -1, true, {});
    add_rule("auto, sparse least-LOO penalty, 3-SE switch, signed", 0, 3, -1, false, {});
    add_rule("auto, sparse least-LOO penalty, 3-SE switch, + group lasso by region", 0, 3, -1, true,
             {0.0});
  }
  if (sparse_rules) {
    add_rule("auto, sparse 1-SE penalty, 1-SE switch, signed", 1, 1, -1, false, {});
    add_rule("auto, sparse least-LOO penalty, 1-SE switch, signed", 0, 1, -1, false, {});
    add_variant("auto, sparse 1-SE penalty, 1-SE switch, against ridge",
                [](retarget::AutoOptions& o) {
                  o.sparse_se = 1;
                  o.sparse_switch_se = 1;
                  o.sparse_against_baseline = true;
                });
    add_variant("auto, sparse least-LOO penalty, 1-SE switch, against ridge",
                [](retarget::AutoOptions& o) {
                  o.sparse_se = 0;
                  o.sparse_switch_se = 1;
                  o.sparse_against_baseline = true;
                });
    add_rule("auto, sparse 1-SE penalty, 2-SE switch", 1, 2, -1, true, {});
    add_rule("auto, sparse least-LOO penalty, 2-SE switch", 0, 2, -1, true, {});
    add_rule("auto, sparse 1-SE penalty, 1-SE switch, disagreement <= 1", 1, 1, 1, true, {});
    add_rule("auto, sparse 1-SE penalty, 1-SE switch, disagreement <= 0.5", 1, 1, 0.5, true, {});
    add_rule("auto, sparse least-LOO penalty, 1-SE switch, disagreement <= 1", 0, 1, 1, true, {});
    add_rule("auto, sparse least-LOO penalty, 1-SE switch, disagreement <= 0.5", 0, 1, 0.5, true,
             {});
    add_rule("auto, sparse 1-SE penalty, 2-SE switch, disagreement <= 0.5", 1, 2, 0.5, true, {});
    add_rule("auto, sparse least-LOO penalty, 2-SE switch, disagreement <= 0.5", 0, 2, 0.5, true,
             {});
    add_rule("auto, sparse least-LOO penalty, 3-SE switch", 0, 3, -1, true, {});
    add_rule("auto, sparse least-LOO penalty, 4-SE switch", 0, 4, -1, true, {});
    add_rule("auto, sparse 1-SE penalty, 1-SE switch, + group lasso by region", 1, 1, -1, true,
             {0.0});
    add_rule("auto, sparse 1-SE penalty, 1-SE switch, + sparse group lasso by region (0.5)", 1, 1,
             -1, true, {0.5});
    add_rule("auto, sparse 1-SE penalty, 2-SE switch, + group lasso by region", 1, 2, -1, true,
             {0.0});
    add_rule("auto, sparse least-LOO penalty, 2-SE switch, + group lasso by region", 0, 2, -1, true,
             {0.0});
  }
  if (ablations) {
    auto& add = add_variant;
    add("auto, labels' clamp +-25% too", [](retarget::AutoOptions& o) { o.clamp_margin = 0.25; });
    add("auto, rig unknown (no clamp)", [](retarget::AutoOptions& o) { o.clamp_to_rig = false; });
    add("auto, rig unknown, labels' clamp +-25%", [](retarget::AutoOptions& o) {
      o.clamp_to_rig = false;
      o.clamp_margin = 0.25;
    });
    add("auto, no prior", [](retarget::AutoOptions& o) { o.prior = false; });
    add("auto, no 1-SE rule", [](retarget::AutoOptions& o) { o.switch_se = 0; });
    add("auto, 2-SE rule", [](retarget::AutoOptions& o) { o.switch_se = 2; });
    add("auto, search from l = 10", [](retarget::AutoOptions& o) { o.min_labels_for_search = 10; });
    add("auto, search at every l", [](retarget::AutoOptions& o) { o.min_labels_for_search = 0; });
    add("auto, search at every l, no 1-SE rule", [](retarget::AutoOptions& o) {
      o.min_labels_for_search = 0;
      o.switch_se = 0;
    });
    add("ridge + prior + rig's clamp (no search)",
        [](retarget::AutoOptions& o) { o.min_labels_for_search = 1000; });
    add("the earlier default (every l, labels' clamp, no prior, rig unknown, no 1-SE)",
        [](retarget::AutoOptions& o) {
          o.min_labels_for_search = 0;
          o.switch_se = 0;
          o.clamp_margin = 0.25;
          o.prior = false;
          o.clamp_to_rig = false;
        });
  }
  if (old_ablations) {
    auto add = [&](const std::string& n, const std::function<void(retarget::AutoOptions&)>& f) {
      retarget::AutoOptions o;
      // As they were run: every l, the labels' clamp, no prior, no rig, no 1-SE rule, and free
      // choice unless they set a margin.
      o.switch_margin = 0;
      o.prior = false;
      o.clamp_to_rig = false;
      o.clamp_margin = 0.25;
      o.switch_se = 0;
      o.min_labels_for_search = 0;
      f(o);
      vars.push_back({n, o});
    };
    add("auto no-clamp", [](retarget::AutoOptions& o) { o.clamp_margin = -1; });
    add("auto clamp 0", [](retarget::AutoOptions& o) { o.clamp_margin = 0; });
    add("auto margin 0.2", [](retarget::AutoOptions& o) { o.switch_margin = 0.2; });
    add("auto margin 0.5", [](retarget::AutoOptions& o) { o.switch_margin = 0.5; });
    add("auto global", [](retarget::AutoOptions& o) { o.per_output = false; });
    add("auto global margin 0.2", [](retarget::AutoOptions& o) {
      o.per_output = false;
      o.switch_margin = 0.2;
    });
    add("auto margin 0.2 no-rbf", [](retarget::AutoOptions& o) {
      o.switch_margin = 0.2;
      o.rbf = false;
    });
    add("auto raw only", [](retarget::AutoOptions& o) { o.scaled = o.rbf = false; });
    add("auto no-raw", [](retarget::AutoOptions& o) { o.raw = false; });
    add("auto no-rbf", [](retarget::AutoOptions& o) { o.rbf = false; });
    add("auto no-graph", [](retarget::AutoOptions& o) { o.betas = {0}; });
    add("auto linear scaled only", [](retarget::AutoOptions& o) { o.raw = o.rbf = false; });
    for (double a : {1e-2, 1e-1, 1.0}) {
      add("fixed raw ridge alpha=" + std::to_string(a).substr(0, 4), [a](retarget::AutoOptions& o) {
        o.scaled = o.rbf = false;
        o.alphas = {a};
        o.clamp_margin = -1;
        o.switch_margin = -1e9;  // always leave the baseline for the one alpha
      });
    }
    for (double a : {1e-3, 1e-2, 1e-1}) {
      add("fixed scaled ridge alpha=" + std::to_string(a).substr(0, 5),
          [a](retarget::AutoOptions& o) {
            o.raw = o.rbf = false;
            o.alphas = {a};
            o.betas = {0};
            o.clamp_margin = -1;
          });
    }
    add("ridge + clamp 0.25", [](retarget::AutoOptions& o) {
      o.scaled = o.rbf = false;
      o.switch_margin = 1;
    });
    for (const std::string sel : {"ted@0.01", "ted@0.001"}) {
      pipes.push_back({sel, "rls-none-linear",
                       [](const Case& c, const std::vector<int>& r, const Eigen::MatrixXd& Y) {
                         return fit_contract(c, r, Y, "rls-none-linear");
                       }});
    }
  }
  for (const auto& [n, o] : vars) {
    if (!only_variants.empty()) {
      bool keep = false;  // '|' separates alternatives
      for (size_t a = 0; a <= only_variants.size();) {
        const size_t e = std::min(only_variants.find('|', a), only_variants.size());
        keep = keep || n.find(only_variants.substr(a, e - a)) != std::string::npos;
        a = e + 1;
      }
      if (!keep) continue;
    }
    const retarget::AutoOptions oo = o;
    pipes.push_back({ablation_selection, n,
                     [oo](const Case& c, const std::vector<int>& r, const Eigen::MatrixXd& Y) {
                       return fit_auto(c, r, Y, oo, 0);
                     }});
  }

  const std::vector<int> label_counts = {6, 8, 12, 15};
  // results[pipe][case][l index]
  std::vector<std::vector<std::vector<Run>>> results(
      pipes.size(),
      std::vector<std::vector<Run>>(cases.size(), std::vector<Run>(label_counts.size())));
  double suggest_seconds = 0;
  for (size_t ci = 0; ci < cases.size(); ++ci) {
    const Case& c = cases[ci];
    std::map<std::string, std::vector<int>> rows15;  // nested prefixes: the l=15 set per selection
    for (size_t li = 0; li < label_counts.size(); ++li) {
      const int l = label_counts[li];
      for (size_t p = 0; p < pipes.size(); ++p) {
        std::vector<int> rows;
        const std::string& sel = pipes[p].selection;
        if (!rows15.count(sel)) {
          const double t0 = now();
          rows15[sel] = select_rows(c, sel, 15);
          suggest_seconds += now() - t0;
        }
        rows.assign(rows15[sel].begin(), rows15[sel].begin() + l);
        Eigen::MatrixXd Y(l, c.truth.cols());
        for (int i = 0; i < l; ++i) Y.row(i) = c.truth.row(rows[static_cast<size_t>(i)]);
        const double t0 = now();
        const Eigen::MatrixXd F = pipes[p].fit(c, rows, Y);
        const double seconds = now() - t0;
        results[p][ci][li] = score(c, rows, F, seconds, l == 8);
      }
    }
    std::fprintf(stderr, "case %zu/%zu %s seed %llu (%d frames, %ld controls) done at %.0f s\n",
                 ci + 1, cases.size(), c.name.c_str(), static_cast<unsigned long long>(c.seed),
                 c.source.num_frames(), static_cast<long>(c.truth.cols()), now() - t_start);
  }

  // Which pipeline is today's loop and which is rls-none-linear on the same selection.
  auto find = [&](const std::string& sel, const std::string& method) -> long {
    for (size_t p = 0; p < pipes.size(); ++p) {
      if (pipes[p].selection == sel && pipes[p].method == method) return static_cast<long>(p);
    }
    return -1;
  };
  const long today = find("farthest", "rls-lle-rbf (today)");
  const long ridge_today = find("farthest", "rls-none-linear");
  for (int group = 0; group < 4; ++group) {
    const int half = group % 2;
    const bool clean_group = group >= 2;
    std::vector<size_t> in;
    for (size_t ci = 0; ci < cases.size(); ++ci) {
      if (cases[ci].clean == clean_group &&
          static_cast<int>(cases[ci].seed % 2) == (half == 0 ? 1 : 0)) {
        in.push_back(ci);
      }
    }
    if (in.empty()) continue;
    std::printf("\n%s%s half (%s seeds): %zu cases; mean over cases\n",
                clean_group ? "CLEAN-TRUTH cases, " : "", half == 0 ? "TUNING" : "HELD-OUT",
                half == 0 ? "odd" : "even", in.size());
    double truth_xt = 0;
    int xt_cases = 0, mesh_cases = 0;
    for (size_t ci : in) {
      if (has_crosstalk(cases[ci])) {
        truth_xt += cases[ci].truth_crosstalk;
        ++xt_cases;
      }
      if (cases[ci].mesh) ++mesh_cases;
    }
    std::printf(
        "cross-talk: mean over the %d cases with brow outputs and mouth-only pairs (the truth's "
        "own: %.4f); vertex mm: mean over the %d mesh cases\n",
        xt_cases, xt_cases ? truth_xt / xt_cases : 0.0, mesh_cases);
    std::printf(
        "| selection | method | RMSE l=6 | l=8 | l=12 | l=15 | max err l=8 | "
        "roughness/truth l=8 | cross-talk l=8 | vertex mm l=8 | fit+apply s l=8 | vs today "
        "l=8 | vs ridge same frames l=8: mean | worst vs ridge l=6 | l=8 | l=12 | l=15 | "
        "worst case l=8 |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (size_t p = 0; p < pipes.size(); ++p) {
      double m[4] = {0, 0, 0, 0}, mx = 0, rough = 0, secs = 0, vs_today = 0, vs_ridge = 0,
             worst = 0, xt = 0, mm = 0;
      double worst_at[4] = {0, 0, 0, 0};  // the worst ratio to ridge at each l
      size_t worst_case = in.empty() ? 0 : in[0];
      // Ridge on the same frames (itself where that pipeline was left out: ratios of 1).
      long ridge = find(pipes[p].selection, "rls-none-linear");
      if (ridge < 0) ridge = static_cast<long>(p);
      for (size_t ci : in) {
        for (int li = 0; li < 4; ++li) {
          const size_t u = static_cast<size_t>(li);
          m[li] += results[p][ci][u].rmse;
          worst_at[li] =
              std::max(worst_at[li],
                       results[p][ci][u].rmse / results[static_cast<size_t>(ridge)][ci][u].rmse);
        }
        const Run& r = results[p][ci][1];
        mx += r.max_error;
        rough += r.rough_ratio;
        secs += r.seconds;
        if (has_crosstalk(cases[ci])) xt += r.crosstalk;
        if (cases[ci].mesh) mm += r.vertex_mm;
        vs_today += r.rmse / results[static_cast<size_t>(today)][ci][1].rmse;
        const double vr = r.rmse / results[static_cast<size_t>(ridge)][ci][1].rmse;
        vs_ridge += vr;
        if (vr > worst) {
          worst = vr;
          worst_case = ci;
        }
      }
      const double k = static_cast<double>(in.size());
      char worst_name[160];
      std::snprintf(worst_name, sizeof worst_name, "%s seed %llu", cases[worst_case].name.c_str(),
                    static_cast<unsigned long long>(cases[worst_case].seed));
      std::printf(
          "| %s | %s | %.4f | %.4f | %.4f | %.4f | %.3f | %.2f | %.4f | %.3f | %.3f | %.3f | "
          "%.3f | %.3f | %.3f | %.3f | %.3f | %s |\n",
          pipes[p].selection.c_str(), pipes[p].method.c_str(), m[0] / k, m[1] / k, m[2] / k,
          m[3] / k, mx / k, rough / k, xt_cases ? xt / xt_cases : 0.0,
          mesh_cases ? mm / mesh_cases : 0.0, secs / k, vs_today / k, vs_ridge / k, worst_at[0],
          worst_at[1], worst_at[2], worst_at[3], worst <= 1.0 ? "-" : worst_name);
    }
    (void)ridge_today;
  }
  std::printf(
      "\n%zu cases, %zu pipelines, label counts 6/8/12/15; suggestion %.1f s; total %.0f s"
      "%s\n",
      cases.size(), pipes.size(), suggest_seconds, now() - t_start,
      every > 1 ? " (takes subsampled)" : "");
  return 0;
}
