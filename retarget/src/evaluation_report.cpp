#include "retarget/evaluation_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace retarget {
namespace {

std::string short_number(double v, int precision = 4) {
  if (!std::isfinite(v)) return "-";
  char s[64];
  std::snprintf(s, sizeof s, "%.*g", precision, v);
  return s;
}

const EvaluationSummary* find_summary(const std::vector<EvaluationSummary>& summary,
                                      const std::string& method, const std::string& selection,
                                      int labels) {
  const auto it = std::find_if(summary.begin(), summary.end(), [&](const EvaluationSummary& e) {
    return e.method == method && e.selection == selection && e.labels == labels;
  });
  return it == summary.end() || it->runs == 0 ? nullptr : &*it;
}

// "rls", "svr-loo", ...; "" for the label-mean baseline, which every group's plot shows.
std::string solver_group(const std::string& method) {
  if (method == "label-mean") return "";
  const bool loo = method.size() > 4 && method.compare(method.size() - 4, 4, "-loo") == 0;
  return method.substr(0, method.find('-')) + (loo ? "-loo" : "");
}

}  // namespace

std::string evaluation_results_csv(const std::vector<EvaluationRow>& rows, bool vertex_errors) {
  std::ostringstream s;
  s << "method,selection,labels,seed,rmse,max_error,roughness,crosstalk,fit_seconds";
  if (vertex_errors) s << ",vertex_mean_mm,vertex_max_mm";
  s << "\n";
  char buf[64];
  auto number = [&](double v) {
    std::snprintf(buf, sizeof buf, "%.9g", std::isfinite(v) ? v : 0.0);
    return std::string(buf);
  };
  for (const auto& r : rows) {
    if (!r.ok) continue;  // failures are listed in report.md
    s << r.method << "," << r.selection << "," << r.labels << "," << r.seed << "," << number(r.rmse)
      << "," << number(r.max_error) << "," << number(r.roughness) << "," << number(r.crosstalk)
      << "," << number(r.fit_seconds);
    if (vertex_errors) s << "," << number(r.extra.at(0)) << "," << number(r.extra.at(1));
    s << "\n";
  }
  return s.str();
}

std::string evaluation_table_markdown(const std::vector<EvaluationSummary>& summary,
                                      const std::vector<std::string>& methods,
                                      const std::vector<int>& labels, const std::string& selection,
                                      size_t measure, int precision) {
  std::ostringstream s;
  s << "| method |";
  for (int l : labels) s << " l=" << l << " |";
  s << "\n|---|";
  for (size_t i = 0; i < labels.size(); ++i) s << "---|";
  s << "\n";
  for (const std::string& m : methods) {
    s << "| " << m << " |";
    for (int l : labels) {
      const EvaluationSummary* e = find_summary(summary, m, selection, l);
      if (!e) {
        s << " failed |";
      } else if (e->runs > 1) {
        s << " " << short_number(e->mean[measure], precision) << " ± "
          << short_number(e->stddev[measure], 2) << " |";
      } else {
        s << " " << short_number(e->mean[measure], precision) << " |";
      }
    }
    s << "\n";
  }
  return s.str();
}

std::string evaluation_report_markdown(const EvaluationReport& report) {
  const EvaluationSetup& setup = *report.evaluation;
  const std::vector<EvaluationSummary> summary = summarize(report.rows);
  std::ostringstream md;
  md << "# rigmap eval: " << report.protocol << " protocol\n\n";
  md << "Command: `" << report.command << "`\n\n";
  for (const std::string& line : report.setup) md << "- " << line << "\n";
  md << "- label counts:";
  for (int l : setup.label_counts) md << " " << l;
  md << "; selections:";
  for (const auto& s : setup.selections) md << " " << s;
  md << "; random seeds 1.." << setup.seeds << " (suggested: seed 0, one run)\n";
  md << "- cross-talk: " << report.crosstalk_pairs << " frame pairs " << setup.crosstalk.lag
     << " frames apart where a mouth channel moves by >= " << setup.crosstalk.mouth_min
     << " and no brow channel by more than " << setup.crosstalk.brow_max << "; brow outputs:";
  for (const std::string& b : report.brow_outputs) md << " " << b;
  md << "\n- the truth itself: roughness " << short_number(report.truth.roughness)
     << ", cross-talk " << short_number(report.truth.crosstalk) << "\n";
  for (const auto& n : report.notes) md << "- note: " << n << "\n";
  md << "\nCells are mean ± population sd over the seeds (random) or the single run (suggested).\n";
  struct Section {
    size_t measure;
    std::string title;
    int precision;
  };
  std::vector<Section> sections = {{kRmse, "Parameter RMSE on the unlabelled frames", 3},
                                   {kMaxError, "Max parameter error on the unlabelled frames", 3}};
  if (report.vertex_errors) {
    sections.push_back({kVertexMeanMm, "Mean vertex error (mm)", 3});
    sections.push_back({kVertexMaxMm, "Max vertex error (mm)", 3});
  }
  sections.push_back({kRoughness, "Roughness (mean |second difference|)", 3});
  sections.push_back({kCrosstalk, "Cross-talk", 3});
  sections.push_back({kFitSeconds, "Fit seconds", 2});
  for (const std::string& selection : setup.selections) {
    for (const Section& s : sections) {
      md << "\n## " << s.title << " (" << selection << ")\n\n"
         << evaluation_table_markdown(summary, report.methods, setup.label_counts, selection,
                                      s.measure, s.precision);
    }
  }
  const bool any_failed =
      std::any_of(report.rows.begin(), report.rows.end(), [](const auto& r) { return !r.ok; });
  if (any_failed) {
    md << "\n## Failed runs\n\n";
    for (const auto& r : report.rows) {
      if (!r.ok) {
        md << "- " << r.method << " " << r.selection << " l=" << r.labels << " seed " << r.seed
           << ": " << r.error << "\n";
      }
    }
  }
  if (!report.views.empty()) {
    md << "\n## Error views\n\n";
    for (const auto& line : report.views) md << line << "\n";
  }
  md << "\n## Plots\n\n";
  for (const auto& p : report.plots) md << "![" << p << "](" << p << ")\n";
  return md.str();
}

std::vector<EvaluationPlot> evaluation_plots(const std::vector<EvaluationSummary>& summary,
                                             const std::vector<std::string>& methods,
                                             const EvaluationSetup& setup, bool vertex_errors,
                                             double truth_crosstalk) {
  std::vector<std::string> groups;
  for (const auto& m : methods) {
    const std::string g = solver_group(m);
    if (!g.empty() && std::find(groups.begin(), groups.end(), g) == groups.end()) {
      groups.push_back(g);
    }
  }
  if (groups.empty()) groups.push_back("label-mean");
  struct Measure {
    size_t index;
    std::string file, label;
  };
  std::vector<Measure> measures = {{kRmse, "rmse", "parameter RMSE on the unlabelled frames"}};
  if (vertex_errors) {
    measures.push_back(
        {kVertexMeanMm, "vertex_mean_mm", "mean vertex error (mm) on the unlabelled frames"});
  }
  std::vector<EvaluationPlot> plots;
  for (const std::string& selection : setup.selections) {
    for (const Measure& measure : measures) {
      for (const std::string& group : groups) {
        EvaluationPlot plot;
        for (const std::string& m : methods) {
          if (solver_group(m) != group && m != "label-mean") continue;
          EvaluationPlotSeries series;
          series.name = m;
          for (int l : setup.label_counts) {
            const EvaluationSummary* e = find_summary(summary, m, selection, l);
            if (!e) continue;
            series.x.push_back(l);
            series.y.push_back(e->mean[measure.index]);
            series.spread.push_back(e->stddev[measure.index]);
          }
          plot.series.push_back(series);
        }
        plot.title =
            measure.file + " vs labels: " + group + " methods, " + selection + " labels" +
            (selection == "random" ? " (mean +/- sd over " + std::to_string(setup.seeds) + " seeds)"
                                   : "");
        plot.x_label = "labelled frames l";
        plot.y_label = measure.label;
        plot.file = "plot_" + measure.file + "_" + selection + "_" + group + ".png";
        plots.push_back(plot);
      }
    }
    const int most_labels = *std::max_element(setup.label_counts.begin(), setup.label_counts.end());
    EvaluationPlot plot;
    plot.bars = true;
    plot.bar_values.push_back({"truth", truth_crosstalk, 0.0});
    for (const std::string& m : methods) {
      const EvaluationSummary* e = find_summary(summary, m, selection, most_labels);
      if (e) plot.bar_values.push_back({m, e->mean[kCrosstalk], e->stddev[kCrosstalk]});
    }
    plot.title = "cross-talk: brow movement when only the mouth moves (" + selection +
                 ", l=" + std::to_string(most_labels) + ")";
    plot.x_label = "mean |change of the brow parameters| over qualifying frame pairs";
    plot.file = "plot_crosstalk_" + selection + ".png";
    plots.push_back(plot);
  }
  return plots;
}

}  // namespace retarget
