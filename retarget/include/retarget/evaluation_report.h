#pragma once
// What `rigmap eval` writes from the rows of retarget/evaluation.h: results.csv, the tables and
// the rest of report.md (text, here), and the content of its plots (series and bars, here; drawn
// by render/plot.h). The mesh protocol (rig/mesh_protocol.h) adds two measures, the vertex
// errors, as the rows' extra columns.

#include <cstddef>
#include <string>
#include <vector>

#include "retarget/evaluation.h"

namespace retarget {

// Indices into EvaluationSummary::mean / stddev.
enum EvaluationMeasure : size_t {
  kRmse = 0,
  kMaxError = 1,
  kRoughness = 2,
  kCrosstalk = 3,
  kFitSeconds = 4,
  kVertexMeanMm = 5,  // mesh protocol
  kVertexMaxMm = 6,   // mesh protocol
};

// results.csv: one line per successful run (failures are listed in report.md); vertex_errors
// adds the two mesh-protocol columns.
std::string evaluation_results_csv(const std::vector<EvaluationRow>& rows, bool vertex_errors);

// A markdown table: one row per method, one column per label count, "mean ± sd" of `measure`
// for `selection` ("failed" where no run succeeded).
std::string evaluation_table_markdown(const std::vector<EvaluationSummary>& summary,
                                      const std::vector<std::string>& methods,
                                      const std::vector<int>& labels, const std::string& selection,
                                      size_t measure, int precision);

// report.md. The lines of `setup` are the protocol's own bullet points (source, truth, rigs).
struct EvaluationReport {
  std::string protocol;            // "parameter" or "mesh"
  std::string command;             // the command line that produced it
  std::vector<std::string> setup;  // bullet lines, without the "- "
  const EvaluationSetup* evaluation = nullptr;
  int crosstalk_pairs = 0;
  std::vector<std::string> brow_outputs;  // names of the brow outputs
  EvaluationRow truth;                    // the truth's own roughness and cross-talk
  std::vector<std::string> notes;
  std::vector<std::string> methods;
  std::vector<EvaluationRow> rows;
  bool vertex_errors = false;
  std::vector<std::string> plots;  // file names, linked at the end
  std::vector<std::string> views;  // the error views' section (markdown lines); none when empty
};
std::string evaluation_report_markdown(const EvaluationReport& report);

// The plots of an evaluation: a line plot per measure, selection and solver group (x = label
// count, log y, mean ± sd), and a cross-talk bar chart per selection at the largest label count.
struct EvaluationPlotSeries {
  std::string name;
  std::vector<double> x, y, spread;
};
struct EvaluationPlotBar {
  std::string label;
  double value = 0.0, spread = 0.0;
};
struct EvaluationPlot {
  std::string file;  // plot_....png
  std::string title, x_label, y_label;
  bool bars = false;  // a bar chart (bars) rather than a line plot (series)
  std::vector<EvaluationPlotSeries> series;
  std::vector<EvaluationPlotBar> bar_values;
};
std::vector<EvaluationPlot> evaluation_plots(const std::vector<EvaluationSummary>& summary,
                                             const std::vector<std::string>& methods,
                                             const EvaluationSetup& setup, bool vertex_errors,
                                             double truth_crosstalk);

}  // namespace retarget
