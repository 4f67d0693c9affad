// A hand-made map as the baseline and as auto's prior, measured: method `mapping` (the map
// applied as it is), ridge (rls-none-linear), auto, and auto + the map as its prior
// (retarget/auto_method.h AutoOptions::prior_weights), on the frames nobody posed.
//
// Cases: every Live Link Face take in <data>/livelinkface/ x 6 generated artist rigs (seeds 1..6,
// retarget/artist_rigs.h), every --every th frame of the take. The generator knows each rig's
// true map: per control, the linear part of each term (its weights times its gain; a slider's
// second term negated; a combination term has none), the held constant as the offset and the
// control's range as the clamp. The map given to `mapping` and the prior is a perturbed copy, as
// a hand-made map is imperfect: every weight off by a factor in [0.7, 1.3], one term missing and
// one extra term (a curve of the take the control does not use, weight in [0.2, 0.6]), drawn from
// the case's seed. Labels: the l frames `rigmap suggest` proposes (medoids), posed from the truth;
// l = 0 is the map alone (the prior with nothing to correct it). auto and auto + prior get what
// `retarget --rig` gives auto: the output names and the rig's control ranges.
// Tuning half: odd rig seeds; held-out half: even. Score: RMSE over the unlabelled valid frames,
// the mean over the half's cases.
//
//   bench_mapping [--data DIR] [--every N] [--labels 0,4,8]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "bench_takes.h"
#include "retarget/artist_rigs.h"
#include "retarget/auto_method.h"
#include "retarget/fit_track.h"
#include "retarget/linear_map.h"
#include "retarget/metrics.h"
#include "retarget/model.h"
#include "retarget/suggest.h"
#include "retarget/suggest_strategies.h"
#include "sequence/sequence_io.h"

namespace {

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// The rig's true linear map over the take's channels.
retarget::LinearMap true_map(const retarget::ArtistRig& rig, const std::vector<std::string>& in) {
  retarget::LinearMap map;
  std::vector<double> lo, hi;
  rig.ranges(lo, hi);
  for (size_t j = 0; j < rig.controls.size(); ++j) {
    const retarget::ArtistControl& c = rig.controls[j];
    retarget::MapOutput out;
    out.control = c.name;
    out.offset = c.constant;
    out.lower = lo[j];
    out.upper = hi[j];
    for (size_t k = 0; k < c.terms.size(); ++k) {
      const retarget::ArtistTerm& t = c.terms[k];
      if (t.product) continue;
      for (size_t q = 0; q < t.inputs.size(); ++q) {
        const std::string& source = in[static_cast<size_t>(t.inputs[q])];
        const double w = (k == 0 ? 1.0 : -1.0) * t.weights[q] * t.gain;
        auto same = std::find_if(out.terms.begin(), out.terms.end(),
                                 [&](const retarget::MapTerm& m) { return m.source == source; });
        if (same != out.terms.end()) {
          same->weight += w;
        } else {
          out.terms.push_back({source, w, 0});
        }
      }
    }
    map.outputs.push_back(out);
  }
  return map;
}

// A hand-made copy: weights x [0.7, 1.3], one term dropped, one extra term.
retarget::LinearMap perturbed(retarget::LinearMap map, const std::vector<std::string>& in,
                              uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> factor(0.7, 1.3), extra(0.2, 0.6);
  std::vector<std::pair<size_t, size_t>> terms;
  for (size_t j = 0; j < map.outputs.size(); ++j) {
    for (size_t k = 0; k < map.outputs[j].terms.size(); ++k) {
      map.outputs[j].terms[k].weight *= factor(rng);
      terms.emplace_back(j, k);
    }
  }
  if (!terms.empty()) {
    const auto [j, k] = terms[std::uniform_int_distribution<size_t>(0, terms.size() - 1)(rng)];
    map.outputs[j].terms.erase(map.outputs[j].terms.begin() + static_cast<long>(k));
  }
  // The extra term: on a control that has terms, from a curve it does not use.
  std::vector<size_t> driven;
  for (size_t j = 0; j < map.outputs.size(); ++j) {
    if (!map.outputs[j].terms.empty()) driven.push_back(j);
  }
  if (!driven.empty()) {
    retarget::MapOutput& o =
        map.outputs[driven[std::uniform_int_distribution<size_t>(0, driven.size() - 1)(rng)]];
    std::set<std::string> used;
    for (const auto& t : o.terms) used.insert(t.source);
    std::vector<std::string> free;
    for (const std::string& name : in) {
      if (!used.count(name)) free.push_back(name);
    }
    if (!free.empty()) {
      const std::string& source =
          free[std::uniform_int_distribution<size_t>(0, free.size() - 1)(rng)];
      o.terms.push_back({source, extra(rng), 0});
    }
  }
  return map;
}

struct Case {
  std::string name;
  uint64_t seed = 0;
  retarget::Sequence source;
  Eigen::MatrixXd truth;
  std::vector<std::string> outputs;
  std::vector<double> rig_min, rig_max;
  retarget::LinearMap map;  // the perturbed map
};

double rmse_unlabelled(const Case& c, const std::vector<int>& rows, Eigen::MatrixXd F) {
  retarget::fill_invalid_rows(F, c.source.valid);
  std::vector<uint8_t> labelled(static_cast<size_t>(c.source.num_frames()), 0);
  for (int r : rows) labelled[static_cast<size_t>(r)] = 1;
  std::vector<int> unl;
  for (int i = 0; i < c.source.num_frames(); ++i) {
    if (c.source.is_valid(i) && !labelled[static_cast<size_t>(i)]) unl.push_back(i);
  }
  return retarget::compare_rows(F, c.truth, unl).rmse;
}

enum Method { kMap, kRidge, kAuto, kAutoPrior, kMethods };
const char* const kNames[kMethods] = {"mapping (the map alone)", "ridge (rls-none-linear)", "auto",
                                      "auto + prior (the map)"};

}  // namespace

int main(int argc, char** argv) {
  std::string data = RIGMAP_SHARED_DATA;
  int every = 8;
  std::vector<int> label_counts = {0, 4, 8};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--data" && i + 1 < argc) {
      data = argv[++i];
    } else if (a == "--every" && i + 1 < argc) {
      every = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--labels" && i + 1 < argc) {
      label_counts.clear();
      std::string list = argv[++i];
      for (size_t at = 0; at <= list.size();) {
        const size_t comma = std::min(list.find(',', at), list.size());
        label_counts.push_back(std::atoi(list.substr(at, comma - at).c_str()));
        at = comma + 1;
      }
    } else {
      std::fprintf(stderr, "usage: bench_mapping [--data DIR] [--every N] [--labels 0,4,8]\n");
      return 2;
    }
  }
  const double t0 = now();
  std::vector<Case> cases;
  const std::vector<std::string> takes = {"S07-001",    "S88-001", "alex_rom_3",
                                          "alex_rom_4", "apfel",   "facial"};
  for (size_t t = 0; t < takes.size(); ++t) {
    const std::string path = data + "/livelinkface/" + takes[t] + ".csv";
    if (!std::filesystem::exists(path)) {
      std::printf("skipping %s (missing)\n", path.c_str());
      continue;
    }
    const retarget::Sequence src = bench::every_nth(retarget::read_sequence(path), every);
    for (uint64_t seed = 1; seed <= 6; ++seed) {
      Case c;
      c.name = takes[t];
      c.seed = seed;
      c.source = src;
      const retarget::ArtistRig rig = retarget::generate_artist_rig(src.channels, seed);
      c.truth = rig.evaluate(src.values);
      c.outputs = rig.names();
      rig.ranges(c.rig_min, c.rig_max);
      c.map = perturbed(true_map(rig, src.channels), src.channels, 1000 * (t + 1) + seed);
      c.map.file = "perturbed map";
      cases.push_back(std::move(c));
    }
  }
  if (cases.empty()) {
    std::printf("no cases (no Live Link Face takes under %s)\n", data.c_str());
    return 1;
  }
  // rmse[method][label count index][case]; NaN where the method does not run (l = 0).
  const size_t L = label_counts.size();
  std::vector<std::vector<std::vector<double>>> rmse(
      kMethods, std::vector<std::vector<double>>(L, std::vector<double>(cases.size(), NAN)));
  for (size_t ci = 0; ci < cases.size(); ++ci) {
    const Case& c = cases[ci];
    const retarget::Model map_model = retarget::mapping_model(c.map, c.source, c.outputs);
    for (size_t li = 0; li < L; ++li) {
      const int l = label_counts[li];
      std::vector<int> rows;
      if (l > 0) {
        retarget::SuggestOptions so;  // medoids, suggest's default
        rows = retarget::suggest_frames(c.source.values, l, c.source.valid, {}, so);
      }
      rmse[kMap][li][ci] = rmse_unlabelled(c, rows, map_model.apply(c.source.values));
      if (l == 0) {  // the prior alone is the map
        rmse[kAutoPrior][li][ci] = rmse[kMap][li][ci];
        continue;
      }
      Eigen::MatrixXd Y(static_cast<long>(rows.size()), c.truth.cols());
      for (size_t i = 0; i < rows.size(); ++i) Y.row(static_cast<long>(i)) = c.truth.row(rows[i]);
      const retarget::Model ridge = retarget::fit(
          c.source.values, rows, Y, retarget::parse_method("rls-none-linear"), c.source.valid);
      rmse[kRidge][li][ci] = rmse_unlabelled(c, rows, ridge.apply(c.source.values));
      retarget::AutoOptions o;
      o.output_names = c.outputs;
      o.rig_min = c.rig_min;
      o.rig_max = c.rig_max;
      const retarget::Model a = retarget::fit_auto(c.source.values, rows, Y, c.source.valid, o,
                                                   nullptr, c.source.channels);
      rmse[kAuto][li][ci] = rmse_unlabelled(c, rows, a.apply(c.source.values));
      retarget::set_map_prior(o, c.map, c.source.channels, c.outputs);
      const retarget::Model ap = retarget::fit_auto(c.source.values, rows, Y, c.source.valid, o,
                                                    nullptr, c.source.channels);
      rmse[kAutoPrior][li][ci] = rmse_unlabelled(c, rows, ap.apply(c.source.values));
    }
  }
  std::printf("bench_mapping: %zu cases (%zu takes x 6 rigs), every %d frames, %.1f s\n",
              cases.size(), cases.size() / 6, every, now() - t0);
  for (int half = 0; half < 2; ++half) {
    std::printf("\n%s half (%s rig seeds): mean RMSE over the unlabelled frames\n",
                half == 0 ? "tuning" : "held-out", half == 0 ? "odd" : "even");
    std::printf("| method |");
    for (int l : label_counts) std::printf(" l = %d |", l);
    std::printf("\n|---|");
    for (size_t li = 0; li < L; ++li) std::printf("---|");
    std::printf("\n");
    for (int m = 0; m < kMethods; ++m) {
      std::printf("| %s |", kNames[m]);
      for (size_t li = 0; li < L; ++li) {
        double sum = 0;
        int count = 0, wins = 0, n = 0;
        for (size_t ci = 0; ci < cases.size(); ++ci) {
          if (static_cast<int>(cases[ci].seed % 2) != (half == 0 ? 1 : 0)) continue;
          const double v = rmse[static_cast<size_t>(m)][li][ci];
          if (std::isnan(v)) continue;
          sum += v;
          ++count;
          // Cases where auto + prior beats auto (or, at l = 0, nothing to compare).
          if (m == kAutoPrior && !std::isnan(rmse[kAuto][li][ci])) {
            ++n;
            wins += v < rmse[kAuto][li][ci];
          }
        }
        if (count == 0) {
          std::printf(" - |");
        } else if (m == kAutoPrior && n > 0) {
          std::printf(" %.4f (%d/%d below auto) |", sum / count, wins, n);
        } else {
          std::printf(" %.4f |", sum / count);
        }
      }
      std::printf("\n");
    }
  }
  return 0;
}
