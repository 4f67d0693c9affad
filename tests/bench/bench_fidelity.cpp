// The fidelity benchmark of the user's loop: suggest l frames (or take seeded random ones), pose
// them from a ground truth, fit, and score the frames nobody posed.
//
// Cases: every Live Link Face take in <data>/livelinkface/ x 6 generated artist rigs (seeds
// 1..6, retarget/artist_rigs.h), plus the built-in take with the built-in artist (seed 7) and
// with a generated rig (seed 8). Tuning half: odd seeds; held-out half: even seeds. Label
// counts 6, 8, 12, 15. Per run: RMSE and max error on the unlabelled valid frames, roughness of
// the result over the truth's (1 = as smooth as the truth), fit + apply seconds.
// Pipelines (selection / method): today's loop (farthest + rls-lle-rbf), farthest, medoids,
// ted, coverage and random (one seeded draw per case) each with label-mean, rls-none-linear and
// auto; `--ablations` adds auto's variants on one selection (--ablation-selection, default
// medoids).
//
//   bench_fidelity [--data DIR] [--every N] [--ablations] [--ablation-selection NAME]
//                  [--smooth SECONDS]
// --every N keeps every Nth frame of each take (default 4, so that it runs in about 3 minutes on
// 2 cores; --every 1 uses whole takes and takes about 20).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "retarget/artist_rigs.h"
#include "retarget/auto_method.h"
#include "retarget/evaluation.h"
#include "retarget/metrics.h"
#include "retarget/model.h"
#include "retarget/sequence_io.h"
#include "retarget/smoothing.h"
#include "retarget/suggest.h"
#include "retarget/suggest_strategies.h"
#include "rig/builtin_performance.h"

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
};

struct Run {
  double rmse = 0, max_error = 0, rough_ratio = 0, seconds = 0;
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
                         const retarget::AutoOptions& o, double smooth) {
  const retarget::Model m = retarget::fit_auto(c.source.values, rows, Y, c.source.valid, o);
  Eigen::MatrixXd F = m.apply(c.source.values);
  retarget::fill_invalid_rows(F, c.source.valid);
  if (smooth > 0) {
    retarget::SmoothOptions so;
    so.seconds = smooth;
    F = retarget::smooth_track(F, c.source.fps, so, c.source.frames);
  }
  return F;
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

Run score(const Case& c, const std::vector<int>& rows, const Eigen::MatrixXd& F, double seconds) {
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
  return r;
}

Case make_case(const std::string& name, uint64_t seed, retarget::Sequence src, int every) {
  if (every > 1) {
    retarget::Sequence s = src;
    const int n = (src.num_frames() + every - 1) / every;
    s.values.resize(n, src.num_channels());
    s.frames.resize(static_cast<size_t>(n));
    s.valid.assign(static_cast<size_t>(n), 1);
    s.timecodes.clear();
    for (int i = 0; i < n; ++i) {
      s.values.row(i) = src.values.row(i * every);
      s.frames[static_cast<size_t>(i)] = i;
      s.valid[static_cast<size_t>(i)] = src.is_valid(i * every) ? 1 : 0;
    }
    s.fps = src.fps / every;
    src = s;
  }
  if (src.valid.empty()) src.valid.assign(static_cast<size_t>(src.num_frames()), 1);
  Case c;
  c.name = name;
  c.seed = seed;
  c.source = std::move(src);
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  std::string data = RIGMAP_SHARED_DATA;
  int every = 4;
  bool ablations = false;
  std::string ablation_selection = "medoids";
  double smooth = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--data" && i + 1 < argc)
      data = argv[++i];
    else if (a == "--every" && i + 1 < argc)
      every = std::atoi(argv[++i]);
    else if (a == "--ablations")
      ablations = true;
    else if (a == "--ablation-selection" && i + 1 < argc)
      ablation_selection = argv[++i];
    else if (a == "--smooth" && i + 1 < argc)
      smooth = std::atof(argv[++i]);
    else {
      std::fprintf(stderr,
                   "usage: bench_fidelity [--data DIR] [--every N] [--ablations] "
                   "[--ablation-selection NAME] [--smooth SECONDS]\n");
      return 2;
    }
  }
  const double t_start = now();
  std::vector<Case> cases;
  const std::vector<std::string> takes = {"S07-001",    "S88-001", "alex_rom_3",
                                          "alex_rom_4", "apfel",   "facial"};
  for (const std::string& take : takes) {
    const std::string path = data + "/livelinkface/" + take + ".csv";
    if (!std::filesystem::exists(path)) {
      std::printf("skipping %s (missing)\n", path.c_str());
      continue;
    }
    const retarget::Sequence src = retarget::read_sequence(path);
    for (uint64_t seed = 1; seed <= 6; ++seed) {
      Case c = make_case(take, seed, src, every);
      const retarget::ArtistRig rig = retarget::generate_artist_rig(c.source.channels, seed);
      c.truth = rig.evaluate(c.source.values);
      cases.push_back(std::move(c));
    }
  }
  {
    const retarget::Sequence perf = rig::builtin_performance();
    Case a = make_case("builtin", 7, perf, 1);
    a.truth = rig::builtin_artist_pose(perf).values;
    cases.push_back(std::move(a));
    Case g = make_case("builtin", 8, perf, 1);
    g.truth = retarget::generate_artist_rig(perf.channels, 8).evaluate(perf.values);
    cases.push_back(std::move(g));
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
  if (ablations) {
    std::vector<std::pair<std::string, retarget::AutoOptions>> vars;
    auto add = [&](const std::string& n, const std::function<void(retarget::AutoOptions&)>& f) {
      retarget::AutoOptions o;
      o.switch_margin = 0;  // the ablations choose freely unless they set a margin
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
    for (int sm : {1, 2, 3}) {
      for (double mg : {0.0, 0.2, 0.5}) {
        add("auto sparse " + std::to_string(sm) + " margin " + std::to_string(mg).substr(0, 3),
            [sm, mg](retarget::AutoOptions& o) {
              o.sparse_max = sm;
              o.switch_margin = mg;
            });
      }
    }
    add("ridge + sparse 2 margin 0.2", [](retarget::AutoOptions& o) {
      o.scaled = o.rbf = false;
      o.alphas = {};
      o.sparse_max = 2;
      o.switch_margin = 0.2;
    });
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
    for (const auto& [n, o] : vars) {
      const retarget::AutoOptions oo = o;
      pipes.push_back({ablation_selection, n,
                       [oo](const Case& c, const std::vector<int>& r, const Eigen::MatrixXd& Y) {
                         return fit_auto(c, r, Y, oo, 0);
                       }});
    }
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
        results[p][ci][li] = score(c, rows, F, now() - t0);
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
  for (int half = 0; half < 2; ++half) {
    std::vector<size_t> in;
    for (size_t ci = 0; ci < cases.size(); ++ci) {
      if (static_cast<int>(cases[ci].seed % 2) == (half == 0 ? 1 : 0)) in.push_back(ci);
    }
    std::printf("\n%s half (%s seeds): %zu cases; mean over cases\n",
                half == 0 ? "TUNING" : "HELD-OUT", half == 0 ? "odd" : "even", in.size());
    std::printf(
        "| selection | method | RMSE l=6 | l=8 | l=12 | l=15 | max err l=8 | "
        "roughness/truth l=8 | fit+apply s l=8 | vs today l=8 | vs ridge same frames "
        "l=8: mean, worst |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (size_t p = 0; p < pipes.size(); ++p) {
      double m[4] = {0, 0, 0, 0}, mx = 0, rough = 0, secs = 0, vs_today = 0, vs_ridge = 0,
             worst = 0;
      const long ridge = find(pipes[p].selection, "rls-none-linear");
      for (size_t ci : in) {
        for (int li = 0; li < 4; ++li) m[li] += results[p][ci][static_cast<size_t>(li)].rmse;
        const Run& r = results[p][ci][1];
        mx += r.max_error;
        rough += r.rough_ratio;
        secs += r.seconds;
        vs_today += r.rmse / results[static_cast<size_t>(today)][ci][1].rmse;
        const double vr = r.rmse / results[static_cast<size_t>(ridge)][ci][1].rmse;
        vs_ridge += vr;
        worst = std::max(worst, vr);
      }
      const double k = static_cast<double>(in.size());
      std::printf(
          "| %s | %s | %.4f | %.4f | %.4f | %.4f | %.3f | %.2f | %.3f | %.3f | %.3f, %.3f |\n",
          pipes[p].selection.c_str(), pipes[p].method.c_str(), m[0] / k, m[1] / k, m[2] / k,
          m[3] / k, mx / k, rough / k, secs / k, vs_today / k, vs_ridge / k, worst);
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
