#include "retarget/tracks.h"

#include "sequence/error.h"

namespace retarget {

std::vector<uint8_t> valid_flags(const Sequence& performance) {
  if (!performance.valid.empty()) return performance.valid;
  return std::vector<uint8_t>(static_cast<size_t>(performance.num_frames()), 1);
}

Eigen::MatrixXd model_inputs(const Model& model, const Sequence& performance,
                             const std::string& performance_file) {
  if (model.input_channels.empty()) {
    if (performance.num_channels() != model.input_dim()) {
      throw InputError(performance_file, 0, 0,
                       "found " + std::to_string(performance.num_channels()) +
                           " channels, expected the model's " + std::to_string(model.input_dim()));
    }
    return performance.values;
  }
  Eigen::MatrixXd inputs(performance.num_frames(), model.input_dim());
  std::vector<std::string> missing;
  for (int j = 0; j < model.input_dim(); ++j) {
    const std::string& name = model.input_channels[static_cast<size_t>(j)];
    const int column = performance.channel_index(name);
    if (column < 0) {
      missing.push_back(name);
    } else {
      inputs.col(j) = performance.values.col(column);
    }
  }
  if (!missing.empty()) {
    std::string list;
    for (size_t i = 0; i < missing.size() && i < 5; ++i) list += (i ? ", " : "") + missing[i];
    if (missing.size() > 5) list += ", ...";
    throw InputError(
        performance_file, 0, 0,
        "lacks " + std::to_string(missing.size()) + " channel(s) the model was fitted on: " + list);
  }
  return inputs;
}

Sequence output_track(const Sequence& performance, const Eigen::MatrixXd& values,
                      const std::vector<std::string>& channels) {
  Sequence track;
  track.channels = channels;
  track.values = values;
  track.fps = performance.fps;
  track.frames = performance.frames;
  track.timecodes = performance.timecodes;
  track.valid.assign(static_cast<size_t>(values.rows()), 1);
  track.format = "csv";
  return track;
}

}  // namespace retarget
