#include "render/review.h"

#include <algorithm>
#include <stdexcept>
#include <utility>

#include "base/error.h"
#include "render/clip.h"
#include "render/timeline.h"

namespace render {

void mark_guessing(const ClipTimeline& timeline, std::vector<double> flag,
                   const std::vector<int64_t>& labelled, const std::vector<int>& rows,
                   ClipOptions& options) {
  if (flag.size() != timeline.frames.size()) {
    throw std::invalid_argument("mark_guessing: " + std::to_string(flag.size()) + " flags for " +
                                std::to_string(timeline.frames.size()) + " rows");
  }
  std::vector<int> strip = rows;
  if (strip.empty()) {
    for (size_t r = 0; r < flag.size(); ++r) strip.push_back(static_cast<int>(r));
  }
  options.curves.shaded.assign(strip.size(), 0);
  options.curves.marks.clear();
  for (size_t i = 0; i < strip.size(); ++i) {
    const size_t row = static_cast<size_t>(strip[i]);
    options.curves.shaded[i] = flag.at(row) > 1.0 ? 1 : 0;
    if (std::find(labelled.begin(), labelled.end(), timeline.frames[row]) != labelled.end()) {
      options.curves.marks.push_back(i);
    }
  }
  options.extrapolation = std::move(flag);
}

std::vector<ClipPanel> truth_error_panels(std::vector<ClipPanel> leading, ClipPanel truth,
                                          std::vector<ClipPanel> methods, ClipOptions& options) {
  std::vector<ClipPanel> panels = std::move(leading);
  const int lead = static_cast<int>(panels.size());
  const int truth_index = lead;
  panels.push_back(std::move(truth));
  std::vector<std::string> captions;
  for (ClipPanel& method : methods) {
    captions.push_back(method.caption);
    panels.push_back(std::move(method));
  }
  panels.resize(panels.size() + static_cast<size_t>(lead) + 1);  // blank under lead and truth
  for (size_t m = 0; m < captions.size(); ++m) {
    ClipPanel error;
    error.guesses = panels[static_cast<size_t>(truth_index) + 1 + m].guesses;
    error.caption = "error: " + captions[m];
    error.error_of = truth_index + 1 + static_cast<int>(m);
    error.error_against = truth_index;
    panels.push_back(std::move(error));
  }
  options.columns = lead + 1 + static_cast<int>(captions.size());
  return panels;
}

void add_track_curves(const retarget::Sequence& track, const std::vector<std::string>& names,
                      const std::vector<int>& rows, const std::string& label_suffix,
                      const std::string& option, const std::string& track_name, CurveSet& curves) {
  for (const std::string& name : names) {
    const int channel = track.channel_index(name);
    if (channel < 0) {
      throw rigmap::InputError(option, "", "'" + name + "' is not a channel of " + track_name);
    }
    std::vector<float> values;
    if (rows.empty()) {
      for (Eigen::Index r = 0; r < track.values.rows(); ++r) {
        values.push_back(static_cast<float>(track.values(r, channel)));
      }
    } else {
      for (int r : rows) values.push_back(static_cast<float>(track.values(r, channel)));
    }
    curves.names.push_back(name + label_suffix);
    curves.values.push_back(std::move(values));
  }
}

}  // namespace render
