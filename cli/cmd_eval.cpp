// rigmap subcommands: eval, solve.
//
// eval, parameter protocol: --source SEQ --truth TRUTH.csv (or builtin:performance +
//   builtin:artist): the truth track gives the labels and the reference for every frame.
// eval, mesh protocol: --source SEQ --actor RIG --character RIG (same topology): the source drives
//   the actor (channels bound by canonical name); the character's true mesh at each frame is the
//   actor's displacement from its neutral added to the character's neutral
//   (rig::transfer_expression); its true controls are the rig-space solve of that mesh
//   (rig::RigSolver). Vertex errors compare the character posed by the predicted controls with
//   the true mesh over the character's face region (rig::active_vertices).
// solve: --rig RIG --mesh POSED.obj | --meshes DIR -o OUT.csv.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "commands.h"
#include "progress.h"
#include "render/image_io.h"
#include "render/plot.h"
#include "retarget/channel_names.h"
#include "retarget/error.h"
#include "retarget/evaluation.h"
#include "retarget/sequence_io.h"
#include "rig/builtin_performance.h"
#include "rig/error.h"
#include "rig/mesh_io.h"
#include "rig/rig.h"
#include "rig/sequence_source.h"
#include "rig/solve.h"
#include "rigmap/atomic_file.h"

namespace cli {

namespace {

namespace fs = std::filesystem;

struct EvalOptions {
  std::string source, truth, actor, character, data_root, out_dir;
  std::vector<int> labels = {4, 6, 8, 10, 12, 15, 20, 30};
  std::vector<std::string> selection = {"suggested", "random"};
  int seeds = 10;
  std::vector<std::string> methods;
  int every = 1;          // use every k-th source frame
  int vertex_every = 1;   // mesh protocol: vertex errors on every k-th frame
  double unit_mm = 10.0;  // mesh units in mm (ICT-FaceKit and the built-in faces: cm)
  double smoothness = 0.0;
  double fps = 0.0;
  int lag = 5;
  std::vector<std::string> argv;  // for the report
};

struct SolveCmdOptions {
  std::string rig, mesh, meshes, output, data_root;
  double smoothness = 0.0;
  double fps = 30.0;
};

void say(const GlobalOptions& g, const std::string& s) {
  if (!g.quiet) std::fprintf(stderr, "rigmap: %s\n", s.c_str());
}

bool starts_with(const std::string& s, const std::string& p) { return s.rfind(p, 0) == 0; }

// Columns by canonical name: mouth (and jaw) channels, brow channels.
std::vector<int> columns_where(const std::vector<std::string>& names, bool brow) {
  std::vector<int> out;
  for (size_t i = 0; i < names.size(); ++i) {
    const std::string c = retarget::canonical_channel_name(names[i]);
    const bool is_brow = c.find("brow") != std::string::npos;
    const bool is_mouth = starts_with(c, "mouth") || starts_with(c, "jaw");
    if (brow ? is_brow : is_mouth) out.push_back(static_cast<int>(i));
  }
  return out;
}

retarget::Sequence read_source(const EvalOptions& o) {
  retarget::ReadOptions ro;
  ro.fps = o.fps;
  retarget::Sequence s = rig::load_sequence(o.source, ro);
  retarget::check_solver_range(s, o.source);
  if (o.every > 1) {
    retarget::Sequence t = s;
    std::vector<int> rows;
    for (int r = 0; r < s.num_frames(); r += o.every) rows.push_back(r);
    t.values.resize(static_cast<Eigen::Index>(rows.size()), s.num_channels());
    t.frames.clear();
    t.valid.clear();
    t.timecodes.clear();
    for (size_t k = 0; k < rows.size(); ++k) {
      t.values.row(static_cast<Eigen::Index>(k)) = s.values.row(rows[k]);
      // Renumbered consecutively so that roughness and cross-talk pairs see neighbours.
      t.frames.push_back(static_cast<int64_t>(k));
      if (!s.valid.empty()) t.valid.push_back(s.valid[static_cast<size_t>(rows[k])]);
    }
    t.fps = s.fps / o.every;
    return t;
  }
  return s;
}

// Truth rows aligned with the source's frames.
Eigen::MatrixXd align_truth(const retarget::Sequence& source, const retarget::Sequence& truth,
                            const std::string& truth_path) {
  Eigen::MatrixXd T(source.num_frames(), truth.num_channels());
  for (int r = 0; r < source.num_frames(); ++r) {
    const int64_t f = source.frames.empty() ? r : source.frames[static_cast<size_t>(r)];
    const int tr = truth.row_of_frame(f);
    if (tr < 0) {
      throw retarget::InputError(truth_path, 0, 0,
                                 "has no frame " + std::to_string(f) +
                                     ", expected a truth value for every frame of the source");
    }
    T.row(r) = truth.values.row(tr);
  }
  if (!T.allFinite()) throw retarget::InputError(truth_path, 0, 0, "holds a non-finite value");
  return T;
}

std::string fmt(double v, int prec = 4) {
  if (!std::isfinite(v)) return "-";
  char s[64];
  std::snprintf(s, sizeof s, "%.*g", prec, v);
  return s;
}

// Writes `text` to dir/name under a temporary name, renamed when complete.
void write_text_file(const fs::path& dir, const std::string& name, const std::string& text) {
  rigmap::write_file_atomically((dir / name).string(), [&](std::ostream& f) { f << text; });
}

struct EvalData {
  std::string protocol;  // "parameter" or "mesh"
  retarget::Sequence source;
  Eigen::MatrixXd X, T;
  std::vector<std::string> outputs;  // names of T's columns
  std::vector<int> brow_outputs;
  std::vector<std::string> notes;
};

std::string csv_results(const std::vector<retarget::EvaluationRow>& rows, bool mesh) {
  std::ostringstream s;
  s << "method,selection,labels,seed,rmse,max_error,roughness,crosstalk,fit_seconds";
  if (mesh) s << ",vertex_mean_mm,vertex_max_mm";
  s << "\n";
  char buf[64];
  auto num = [&](double v) {
    std::snprintf(buf, sizeof buf, "%.9g", std::isfinite(v) ? v : 0.0);
    return std::string(buf);
  };
  for (const auto& r : rows) {
    if (!r.ok) continue;  // failures are listed in report.md
    s << r.method << "," << r.selection << "," << r.labels << "," << r.seed << "," << num(r.rmse)
      << "," << num(r.max_error) << "," << num(r.roughness) << "," << num(r.crosstalk) << ","
      << num(r.fit_seconds);
    if (mesh) s << "," << num(r.extra.at(0)) << "," << num(r.extra.at(1));
    s << "\n";
  }
  return s.str();
}

// A table: one row per method, one column per label count, "mean ± sd" of measure k.
std::string markdown_table(const std::vector<retarget::EvaluationSummary>& sum,
                           const std::vector<std::string>& methods, const std::vector<int>& labels,
                           const std::string& selection, size_t k, int prec) {
  std::ostringstream s;
  s << "| method |";
  for (int l : labels) s << " l=" << l << " |";
  s << "\n|---|";
  for (size_t i = 0; i < labels.size(); ++i) s << "---|";
  s << "\n";
  for (const std::string& m : methods) {
    s << "| " << m << " |";
    for (int l : labels) {
      const auto it =
          std::find_if(sum.begin(), sum.end(), [&](const retarget::EvaluationSummary& e) {
            return e.method == m && e.selection == selection && e.labels == l;
          });
      if (it == sum.end() || it->runs == 0) {
        s << " failed |";
      } else if (it->runs > 1) {
        s << " " << fmt(it->mean[k], prec) << " ± " << fmt(it->stddev[k], 2) << " |";
      } else {
        s << " " << fmt(it->mean[k], prec) << " |";
      }
    }
    s << "\n";
  }
  return s.str();
}

std::string solver_group(const std::string& m) {
  if (m == "label-mean") return "";
  const bool loo = m.size() > 4 && m.compare(m.size() - 4, 4, "-loo") == 0;
  return m.substr(0, m.find('-')) + (loo ? "-loo" : "");
}

void write_plots(const fs::path& dir, const std::vector<retarget::EvaluationSummary>& sum,
                 const std::vector<std::string>& methods, const EvalOptions& o, bool mesh,
                 const retarget::EvaluationRow& truth, std::vector<std::string>& written) {
  std::vector<std::string> groups;
  for (const auto& m : methods) {
    const std::string g = solver_group(m);
    if (!g.empty() && std::find(groups.begin(), groups.end(), g) == groups.end())
      groups.push_back(g);
  }
  if (groups.empty()) groups.push_back("label-mean");
  const bool have_mean = std::find(methods.begin(), methods.end(), "label-mean") != methods.end();
  struct Measure {
    size_t k;
    std::string file, label;
  };
  std::vector<Measure> measures = {{0, "rmse", "parameter RMSE on the unlabelled frames"}};
  if (mesh)
    measures.push_back({5, "vertex_mean_mm", "mean vertex error (mm) on the unlabelled frames"});
  for (const std::string& sel : o.selection) {
    for (const Measure& me : measures) {
      for (const std::string& g : groups) {
        std::vector<render::PlotSeries> series;
        for (const std::string& m : methods) {
          if (solver_group(m) != g && !(m == "label-mean")) continue;
          if (m == "label-mean" && !have_mean) continue;
          render::PlotSeries ps;
          ps.name = m;
          for (int l : o.labels) {
            const auto it =
                std::find_if(sum.begin(), sum.end(), [&](const retarget::EvaluationSummary& e) {
                  return e.method == m && e.selection == sel && e.labels == l;
                });
            if (it == sum.end() || it->runs == 0) continue;
            ps.x.push_back(l);
            ps.y.push_back(it->mean[me.k]);
            ps.spread.push_back(it->stddev[me.k]);
          }
          series.push_back(ps);
        }
        render::PlotOptions po;
        po.title =
            me.file + " vs labels: " + g + " methods, " + sel + " labels" +
            (sel == "random" ? " (mean +/- sd over " + std::to_string(o.seeds) + " seeds)" : "");
        po.x_label = "labelled frames l";
        po.y_label = me.label;
        po.log_y = true;
        const std::string name = "plot_" + me.file + "_" + sel + "_" + g + ".png";
        render::write_image(render::line_plot(series, po), (dir / name).string());
        written.push_back(name);
      }
    }
    // Cross-talk bars at the largest label count.
    const int lmax = *std::max_element(o.labels.begin(), o.labels.end());
    std::vector<render::PlotBar> bars;
    bars.push_back({"truth", truth.crosstalk, 0.0});
    for (const std::string& m : methods) {
      const auto it =
          std::find_if(sum.begin(), sum.end(), [&](const retarget::EvaluationSummary& e) {
            return e.method == m && e.selection == sel && e.labels == lmax;
          });
      if (it == sum.end() || it->runs == 0) continue;
      bars.push_back({m, it->mean[3], it->stddev[3]});
    }
    render::PlotOptions po;
    po.title = "cross-talk: brow movement when only the mouth moves (" + sel +
               ", l=" + std::to_string(lmax) + ")";
    po.x_label = "mean |change of the brow parameters| over qualifying frame pairs";
    po.height = 300;
    const std::string name = "plot_crosstalk_" + sel + ".png";
    render::write_image(render::bar_chart(bars, po), (dir / name).string());
    written.push_back(name);
  }
}

EvalData load_parameter_protocol(const EvalOptions& o, const GlobalOptions& g) {
  EvalData d;
  d.protocol = "parameter";
  d.source = read_source(o);
  retarget::Sequence truth;
  if (o.truth == "builtin:artist") {
    truth = rig::builtin_artist_pose(d.source);
  } else {
    truth = rig::load_sequence(o.truth);
  }
  d.T = align_truth(d.source, truth, o.truth);
  d.X = d.source.values;
  d.outputs = truth.channels;
  d.brow_outputs = columns_where(d.outputs, true);
  say(g, "eval: parameter protocol, " + std::to_string(d.X.rows()) + " frames, " +
             std::to_string(d.X.cols()) + " source channels, " + std::to_string(d.T.cols()) +
             " truth channels");
  return d;
}

// Mesh-protocol state kept for the vertex-error callback.
struct MeshTruth {
  std::unique_ptr<rig::Rig> character;
  std::unique_ptr<rig::RigSolver> solver;
  std::vector<int> rows;                // frames with stored true meshes
  std::vector<int> slot;                // per frame row: index into meshes or -1
  std::vector<Eigen::MatrixXf> meshes;  // #A x 3 true positions (character's active vertices)
  double fit_floor_mean = 0.0, fit_floor_max = 0.0;
};

EvalData load_mesh_protocol(const EvalOptions& o, const GlobalOptions& g, MeshTruth& mt) {
  EvalData d;
  d.protocol = "mesh";
  d.source = read_source(o);
  rig::LoadOptions lo;
  lo.data_root = data_root_or_default(o.data_root);
  const rig::Rig actor = rig::load_rig(o.actor, lo);
  mt.character = std::make_unique<rig::Rig>(rig::load_rig(o.character, lo));
  const rig::Rig& ch = *mt.character;
  if (actor.neutral().trimesh.n_vertices() != ch.neutral().trimesh.n_vertices())
    throw UsageError("--actor " + o.actor + " has " +
                     std::to_string(actor.neutral().trimesh.n_vertices()) +
                     " vertices and --character " + o.character + " " +
                     std::to_string(ch.neutral().trimesh.n_vertices()) +
                     ": the mesh protocol needs one topology");
  const auto binding = retarget::bind_channels(d.source.channels, actor.parameter_names());
  if (binding.num_bound() == 0)
    throw UsageError("--source " + o.source + ": none of its channels names a parameter of " +
                     o.actor);
  say(g, "eval: mesh protocol, " + std::to_string(binding.num_bound()) + " of " +
             std::to_string(actor.parameter_names().size()) + " actor parameters bound");
  rig::RigSolver actor_pose(actor);
  mt.solver = std::make_unique<rig::RigSolver>(ch);
  const Eigen::MatrixXd A0 = rig::mesh_positions(actor.neutral());
  const Eigen::MatrixXd C0 = rig::mesh_positions(ch.neutral());
  const std::vector<int>& active = mt.solver->active();
  const int N = d.source.num_frames();
  const Eigen::VectorXd defaults = actor.default_parameters();
  d.T.resize(N, static_cast<Eigen::Index>(ch.parameter_names().size()));
  mt.slot.assign(static_cast<size_t>(N), -1);
  rig::SolveOptions so;
  Eigen::VectorXd start = ch.default_parameters();
  Progress progress("solve ground truth", N, g.quiet);
  double floor_sum = 0.0;
  long floor_count = 0;
  for (int r = 0; r < N; ++r) {
    Eigen::VectorXd p = defaults;
    for (size_t t = 0; t < binding.source_of_target.size(); ++t) {
      const int s = binding.source_of_target[t];
      if (s >= 0) p[static_cast<Eigen::Index>(t)] = d.source.values(r, s);
    }
    const Eigen::MatrixXd target = rig::transfer_expression(A0, actor_pose.pose(p), C0);
    const rig::SolveResult res = mt.solver->solve(target, so, start);
    start = res.parameters;
    d.T.row(r) = res.parameters.transpose();
    if (d.source.is_valid(r) && r % o.vertex_every == 0) {
      Eigen::MatrixXf m(static_cast<Eigen::Index>(active.size()), 3);
      for (size_t k = 0; k < active.size(); ++k)
        m.row(static_cast<Eigen::Index>(k)) = target.row(active[k]).cast<float>();
      mt.slot[static_cast<size_t>(r)] = static_cast<int>(mt.meshes.size());
      mt.meshes.push_back(std::move(m));
      mt.rows.push_back(r);
      // The fit floor: how far the character rig's best pose is from the true mesh.
      const Eigen::MatrixXd fitted = mt.solver->pose_active(res.parameters);
      const Eigen::VectorXd dist = (fitted - mt.meshes.back().cast<double>()).rowwise().norm();
      floor_sum += dist.sum();
      floor_count += dist.size();
      mt.fit_floor_max = std::max(mt.fit_floor_max, dist.maxCoeff() * o.unit_mm);
    }
    progress.update(r + 1);
  }
  progress.finish();
  mt.fit_floor_mean = floor_count ? floor_sum / static_cast<double>(floor_count) * o.unit_mm : 0.0;
  if (o.smoothness > 0.0) d.notes.push_back("--smoothness is used by `rigmap solve` only");
  d.X = d.source.values;
  d.outputs = ch.parameter_names();
  for (size_t i = 0; i < ch.controls.size(); ++i)
    if (ch.controls[i].group == "brows" ||
        retarget::canonical_channel_name(ch.controls[i].name).find("brow") != std::string::npos)
      d.brow_outputs.push_back(static_cast<int>(i));
  if (ch.controls.empty()) d.brow_outputs = columns_where(d.outputs, true);
  return d;
}

void run_eval(const EvalOptions& o, const GlobalOptions& g) {
  const bool mesh = !o.actor.empty() || !o.character.empty();
  if (mesh && (o.actor.empty() || o.character.empty()))
    throw UsageError("the mesh protocol needs both --actor and --character");
  if (mesh && !o.truth.empty())
    throw UsageError(
        "give --truth (parameter protocol) or --actor/--character (mesh protocol), not both");
  if (!mesh && o.truth.empty())
    throw UsageError("give --truth TRUTH.csv (or builtin:artist), or --actor and --character");
  if (o.truth == "builtin:artist" && o.source != "builtin:performance" && !o.source.empty()) {
    // The built-in artist reads ARKit channels by canonical name: any take with them works.
  }
  if (o.every < 1 || o.vertex_every < 1)
    throw UsageError("--every and --vertex-every must be >= 1");
  const fs::path dir(o.out_dir);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir, ec))
    throw StageError("-o " + o.out_dir + ": cannot create the folder");

  MeshTruth mt;
  EvalData d = mesh ? load_mesh_protocol(o, g, mt) : load_parameter_protocol(o, g);

  retarget::EvaluationSetup setup;
  setup.label_counts = o.labels;
  setup.selections = o.selection;
  setup.seeds = o.seeds;
  setup.methods = o.methods;
  setup.valid = d.source.valid;
  setup.frames = d.source.frames;
  setup.crosstalk.mouth_columns = columns_where(d.source.channels, false);
  setup.crosstalk.brow_columns = columns_where(d.source.channels, true);
  setup.crosstalk.brow_outputs = d.brow_outputs;
  setup.crosstalk.lag = o.lag;
  if (mesh) {
    setup.extra_columns = {"vertex_mean_mm", "vertex_max_mm"};
    const double unit = o.unit_mm;
    setup.extra = [&mt, unit](const Eigen::MatrixXd& F, const std::vector<int>& unlabelled) {
      double sum = 0.0, worst = 0.0;
      long count = 0;
      for (int r : unlabelled) {
        const int s = mt.slot[static_cast<size_t>(r)];
        if (s < 0) continue;
        const Eigen::MatrixXd X = mt.solver->pose_active(F.row(r).transpose());
        const Eigen::VectorXd dist =
            (X - mt.meshes[static_cast<size_t>(s)].cast<double>()).rowwise().norm();
        sum += dist.sum();
        count += dist.size();
        worst = std::max(worst, dist.maxCoeff());
      }
      return std::vector<double>{count ? sum / static_cast<double>(count) * unit : 0.0,
                                 worst * unit};
    };
  }
  std::unique_ptr<Progress> progress;
  setup.progress = [&](int done, int total, const std::string& what) {
    if (!progress) progress = std::make_unique<Progress>("eval", total, g.quiet);
    progress->update(done);
    if (g.verbose) std::fprintf(stderr, "rigmap: eval: %s\n", what.c_str());
  };
  const auto rows = retarget::evaluate_methods(d.X, d.T, setup);
  if (progress) progress->finish();
  const retarget::EvaluationRow truth = retarget::truth_row(d.X, d.T, setup);
  const auto sum = retarget::summarize(rows);
  const std::vector<std::string> methods =
      o.methods.empty() ? retarget::default_evaluation_methods() : o.methods;

  // results.csv
  write_text_file(dir, "results.csv", csv_results(rows, mesh));
  // plots
  std::vector<std::string> plots;
  write_plots(dir, sum, methods, o, mesh, truth, plots);
  // report.md
  std::ostringstream md;
  md << "# rigmap eval: " << d.protocol << " protocol\n\n";
  md << "Command: `";
  for (size_t i = 0; i < o.argv.size(); ++i) md << (i ? " " : "") << o.argv[i];
  md << "`\n\n";
  md << "- source: " << o.source << " (" << d.X.rows() << " frames"
     << (o.every > 1 ? ", every " + std::to_string(o.every) + "th frame of the take" : "") << ", "
     << d.X.cols() << " channels)\n";
  if (mesh) {
    md << "- actor: " << o.actor << "; character: " << o.character << " (" << d.T.cols()
       << " controls; truth = rig-space solve of the transferred actor mesh)\n";
    md << "- vertex errors over the character's " << mt.solver->active().size()
       << " face-region vertices on " << mt.rows.size() << " frames (every " << o.vertex_every
       << "), in mm (1 mesh unit = " << o.unit_mm << " mm)\n";
    md << "- fit floor (the character's best pose vs the true mesh): mean "
       << fmt(mt.fit_floor_mean) << " mm, max " << fmt(mt.fit_floor_max) << " mm\n";
  } else {
    md << "- truth: " << o.truth << " (" << d.T.cols() << " channels)\n";
  }
  md << "- label counts:";
  for (int l : o.labels) md << " " << l;
  md << "; selections:";
  for (const auto& s : o.selection) md << " " << s;
  md << "; random seeds 1.." << o.seeds << " (suggested: seed 0, one run)\n";
  md << "- cross-talk: "
     << retarget::crosstalk_pairs(d.X, setup.crosstalk, setup.valid, setup.frames).size()
     << " frame pairs " << o.lag
     << " frames apart where a mouth channel moves by >= " << setup.crosstalk.mouth_min
     << " and no brow channel by more than " << setup.crosstalk.brow_max << "; brow outputs:";
  for (int b : d.brow_outputs) md << " " << d.outputs[static_cast<size_t>(b)];
  md << "\n- the truth itself: roughness " << fmt(truth.roughness) << ", cross-talk "
     << fmt(truth.crosstalk) << "\n";
  for (const auto& n : d.notes) md << "- note: " << n << "\n";
  md << "\nCells are mean ± population sd over the seeds (random) or the single run (suggested).\n";
  struct Section {
    size_t k;
    std::string title;
    int prec;
  };
  std::vector<Section> sections = {{0, "Parameter RMSE on the unlabelled frames", 3},
                                   {1, "Max parameter error on the unlabelled frames", 3}};
  if (mesh) {
    sections.push_back({5, "Mean vertex error (mm)", 3});
    sections.push_back({6, "Max vertex error (mm)", 3});
  }
  sections.push_back({2, "Roughness (mean |second difference|)", 3});
  sections.push_back({3, "Cross-talk", 3});
  sections.push_back({4, "Fit seconds", 2});
  for (const std::string& sel : o.selection)
    for (const Section& s : sections)
      md << "\n## " << s.title << " (" << sel << ")\n\n"
         << markdown_table(sum, methods, o.labels, sel, s.k, s.prec);
  int failed = 0;
  for (const auto& r : rows) failed += r.ok ? 0 : 1;
  if (failed) {
    md << "\n## Failed runs\n\n";
    for (const auto& r : rows)
      if (!r.ok)
        md << "- " << r.method << " " << r.selection << " l=" << r.labels << " seed " << r.seed
           << ": " << r.error << "\n";
  }
  md << "\n## Plots\n\n";
  for (const auto& p : plots) md << "![" << p << "](" << p << ")\n";
  write_text_file(dir, "report.md", md.str());
  say(g, "eval: " + std::to_string(rows.size()) + " runs (" + std::to_string(failed) +
             " failed); wrote " + (dir / "report.md").string() + ", results.csv and " +
             std::to_string(plots.size()) + " plots");
}

void run_solve(const SolveCmdOptions& o, const GlobalOptions& g) {
  if (o.mesh.empty() == o.meshes.empty())
    throw UsageError("give one of --mesh POSED.obj or --meshes DIR");
  {
    std::string e = fs::path(o.output).extension().string();
    if (e != ".csv" && e != ".anim")
      throw UsageError("-o " + o.output + ": expected a .csv or .anim file");
  }
  rig::LoadOptions lo;
  lo.data_root = data_root_or_default(o.data_root);
  const rig::Rig r = rig::load_rig(o.rig, lo);
  std::vector<std::string> files;
  if (!o.mesh.empty()) {
    files.push_back(o.mesh);
  } else {
    std::error_code ec;
    if (!fs::is_directory(o.meshes, ec))
      throw UsageError("--meshes " + o.meshes + ": not a folder");
    for (const auto& e : fs::directory_iterator(o.meshes)) {
      std::string ext = e.path().extension().string();
      std::transform(ext.begin(), ext.end(), ext.begin(),
                     [](unsigned char c) { return std::tolower(c); });
      if (e.is_regular_file() && (ext == ".obj" || ext == ".ply" || ext == ".off"))
        files.push_back(e.path().string());
    }
    std::sort(files.begin(), files.end());
    if (files.empty())
      throw UsageError("--meshes " + o.meshes + ": holds no .obj, .ply or .off mesh");
  }
  std::vector<Eigen::MatrixXd> targets;
  for (const auto& f : files) {
    const rig::Mesh m = rig::read_mesh(f);
    if (m.trimesh.n_vertices() != r.neutral().trimesh.n_vertices())
      throw rig::InputError(
          f, "",
          "has " + std::to_string(m.trimesh.n_vertices()) + " vertices, expected the rig's " +
              std::to_string(r.neutral().trimesh.n_vertices()) + " (same topology)");
    targets.push_back(rig::mesh_positions(m));
  }
  rig::SolveOptions so;
  so.smoothness = o.smoothness;
  std::vector<rig::SolveResult> res;
  Progress progress("solve", static_cast<int64_t>(targets.size()), g.quiet);
  const Eigen::MatrixXd P =
      rig::solve_rig_sequence(r, targets, so, &res, [&](int done) { progress.update(done); });
  progress.finish();
  retarget::Sequence s;
  s.channels = r.parameter_names();
  s.values = P;
  s.fps = o.fps;
  for (size_t i = 0; i < targets.size(); ++i) s.frames.push_back(static_cast<int64_t>(i));
  s.format = "csv";
  retarget::write_sequence(s, o.output);
  double worst = 0.0, rms = 0.0;
  for (const auto& x : res)
    worst = std::max(worst, x.residual_max), rms = std::max(rms, x.residual_rms);
  say(g, "solve: " + std::to_string(targets.size()) + " mesh(es), residual rms <= " + fmt(rms) +
             ", max " + fmt(worst) + " (mesh units); wrote " + o.output);
  if (g.verbose)
    for (size_t i = 0; i < files.size(); ++i)
      std::fprintf(stderr, "rigmap: solve: frame %zu = %s (%d iterations, rms %s)\n", i,
                   files[i].c_str(), res[i].iterations, fmt(res[i].residual_rms).c_str());
}

}  // namespace

void add_eval_commands(CLI::App& app, const GlobalOptions& global) {
  auto eo = std::make_shared<EvalOptions>();
  CLI::App* eval = app.add_subcommand(
      "eval", "Score the retargeting methods against ground truth (report.md, results.csv, plots)");
  eval->add_option("--source", eo->source,
                   "Source performance (CSV, Live Link Face, .anim) or builtin:performance")
      ->required();
  eval->add_option(
      "--truth", eo->truth,
      "Parameter protocol: the true rig parameters of every source frame (CSV), or builtin:artist");
  eval->add_option("--actor", eo->actor,
                   "Mesh protocol: the rig the source drives (e.g. the ICT-FaceKit folder)");
  eval->add_option("--character", eo->character,
                   "Mesh protocol: the character rig, same topology as the actor");
  eval->add_option(
      "--data-root", eo->data_root,
      "Folder for data: paths in rig JSON (default $RIGMAP_DATA_ROOT or ../shared/data)");
  eval->add_option("-o,--output", eo->out_dir, "Output folder")->required();
  eval->add_option("--labels", eo->labels, "Label counts (default 4,6,8,10,12,15,20,30)")
      ->delimiter(',');
  eval->add_option("--selection", eo->selection, "suggested and/or random (default both)")
      ->delimiter(',');
  eval->add_option("--seeds", eo->seeds, "Random selections: seeds 1..S (default 10)");
  eval->add_option("--methods", eo->methods,
                   "Methods <solver>-<regularizer>-<kernel>[-loo] or label-mean (default: all 37)")
      ->delimiter(',');
  eval->add_option("--every", eo->every, "Use every k-th frame of the source (default 1)");
  eval->add_option("--vertex-every", eo->vertex_every,
                   "Mesh protocol: vertex errors on every k-th frame (default 1)");
  eval->add_option("--unit-mm", eo->unit_mm, "Millimetres per mesh unit (default 10: centimetres)");
  eval->add_option("--crosstalk-lag", eo->lag,
                   "Frames between the two frames of a cross-talk pair (default 5)");
  eval->add_option("--fps", eo->fps, "Override the source frame rate");
  eval->callback([eo, &global, eval]() {
    eo->argv = {"rigmap", "eval"};
    for (const CLI::Option* opt : eval->get_options()) {
      if (opt->count() == 0 || opt->get_name() == "--help") continue;
      std::string joined;
      for (const auto& r : opt->results()) joined += (joined.empty() ? "" : ",") + r;
      eo->argv.push_back(opt->get_name().substr(0, opt->get_name().find(',')));
      eo->argv.push_back(joined);
    }
    run_eval(*eo, global);
  });

  auto so = std::make_shared<SolveCmdOptions>();
  CLI::App* solve = app.add_subcommand(
      "solve", "Control values whose posed mesh is closest to a target mesh (rig-space solve)");
  solve
      ->add_option("--rig", so->rig,
                   "Rig: .rig.json, OBJ folder, .glb, builtin:actor, builtin:character")
      ->required();
  solve->add_option("--mesh", so->mesh, "One posed mesh (OBJ/PLY/OFF) of the rig's topology");
  solve->add_option("--meshes", so->meshes,
                    "A folder of posed meshes, one frame each in name order");
  solve->add_option("-o,--output", so->output, "Control values (.csv or .anim)")->required();
  solve->add_option("--data-root", so->data_root, "Folder for data: paths in rig JSON");
  solve->add_option("--smoothness", so->smoothness,
                    "Weight of |p_t - p_{t-1}|^2 over frames (default 0)");
  solve->add_option("--fps", so->fps, "Frame rate written with the values (default 30)");
  solve->callback([so, &global]() { run_solve(*so, global); });
}

}  // namespace cli
