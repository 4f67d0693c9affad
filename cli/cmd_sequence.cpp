// rigmap subcommands: info, convert.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>

#include "commands.h"
#include "pipeline/sequence_options.h"
#include "retarget/model_io.h"
#include "retarget/model_map.h"
#include "rig/sequence_source.h"
#include "sequence/anim.h"
#include "sequence/error.h"
#include "sequence/livelinkface.h"
#include "sequence/sequence_io.h"
#include "source_flags.h"

namespace cli {

using pipeline::load_source_sequence;

namespace {

struct InfoOptions {
  std::string path;
  retarget::ReadOptions read;  // add_source_flags; --from-node sets read.node
  std::string data_root;
};

struct ConvertOptions {
  std::string input, output;
  retarget::ReadOptions read;  // add_source_flags; --from-node sets read.node
  std::string node = "rig";
  bool drop_invalid = false, keep_invalid = false;
  std::vector<std::string> channels;
};

void print_sequence_info(const std::string& path, const retarget::Sequence& sequence) {
  std::printf("%s\n", path.c_str());
  std::printf("  format:       %s\n", retarget::describe_format(sequence.format).c_str());
  const int frame_count = sequence.num_frames();
  if (frame_count > 0) {
    const int64_t first = sequence.frames.front(), last = sequence.frames.back();
    const int64_t missing = (last - first + 1) - frame_count;
    std::printf(
        "  frames:       %d (frame %lld to %lld%s)\n", frame_count, static_cast<long long>(first),
        static_cast<long long>(last),
        missing > 0 ? (", " + std::to_string(missing) + " missing in between").c_str() : "");
  } else {
    std::printf("  frames:       0\n");
  }
  const int invalid = frame_count - sequence.num_valid();
  if (invalid > 0) {
    std::printf("  valid frames: %d (%d marked invalid: tracking lost)\n", sequence.num_valid(),
                invalid);
  } else {
    std::printf("  valid frames: %d (all)\n", sequence.num_valid());
  }
  std::printf("  channels:     %d\n", sequence.num_channels());
  std::printf("  frame rate:   %g fps\n", sequence.fps);
  if (frame_count > 0) {
    const int64_t periods = sequence.frames.back() - sequence.frames.front() + 1;
    const double duration = static_cast<double>(periods) / sequence.fps;
    std::printf("  duration:     %.3f s (%lld frame periods)\n", duration,
                static_cast<long long>(periods));
  }
  if (!sequence.timecodes.empty()) {
    std::printf("  timecodes:    %s to %s\n",
                retarget::format_livelinkface_timecode(sequence.timecodes.front()).c_str(),
                retarget::format_livelinkface_timecode(sequence.timecodes.back()).c_str());
  }
  for (const std::string& note : sequence.notes) std::printf("  note:         %s\n", note.c_str());
  size_t width = 7;
  for (const std::string& channel : sequence.channels) width = std::max(width, channel.size());
  std::printf("  %-*s %14s %14s %14s   (over valid frames)\n", static_cast<int>(width), "channel",
              "min", "max", "mean");
  for (int channel = 0; channel < sequence.num_channels(); ++channel) {
    double minimum = std::numeric_limits<double>::infinity(), maximum = -minimum, sum = 0;
    int count = 0;
    for (int row = 0; row < frame_count; ++row) {
      if (!sequence.is_valid(row)) continue;
      const double value = sequence.values(row, channel);
      minimum = std::min(minimum, value);
      maximum = std::max(maximum, value);
      sum += value;
      ++count;
    }
    const char* name = sequence.channels[channel].c_str();
    if (count == 0) {
      std::printf("  %-*s %14s %14s %14s\n", static_cast<int>(width), name, "-", "-", "-");
    } else {
      std::printf("  %-*s %14.6g %14.6g %14.6g\n", static_cast<int>(width), name, minimum, maximum,
                  sum / count);
    }
  }
}

// A rigmap model file (retarget --model-out): a .json whose text names the model format.
bool is_model_file(const std::string& path) {
  if (std::filesystem::path(path).extension() != ".json") return false;
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return false;
  char buf[4096];
  const size_t got = std::fread(buf, 1, sizeof buf, f);
  std::fclose(f);
  return std::string(buf, got).find("\"rigmap-model\"") != std::string::npos;
}

void print_model_info(const std::string& path) {
  const retarget::Model model = retarget::load_model(path);
  std::printf("%s\n", path.c_str());
  std::printf("  format:       rigmap model (%s)\n", model.method().c_str());
  std::printf("  inputs:       %d channels\n", model.input_dim());
  std::printf("  outputs:      %d channels\n", model.output_dim());
  std::printf("  labels:       %d (fitted on %d frames)\n", model.num_labels, model.fit_frames);
  if (model.neutral.size() > 0) {  // the fit take's neutral (retarget --neutral)
    std::printf("  neutral:      ");
    for (int j = 0; j < model.input_dim(); ++j) {
      const bool named = static_cast<int>(model.input_channels.size()) == model.input_dim();
      std::printf("%s%s=%.4g", j ? " " : "",
                  named ? model.input_channels[static_cast<size_t>(j)].c_str()
                        : ("x" + std::to_string(j)).c_str(),
                  model.neutral(j));
    }
    std::printf("\n");
  }
  std::printf("  what each output learnt:\n");
  for (const std::string& line : retarget::output_map_lines(model)) {
    std::printf("    %s\n", line.c_str());
  }
  const std::vector<std::string> adjusted =
      retarget::adjustment_lines(model.adjustments, model.output_channels);
  if (!adjusted.empty()) {
    std::printf("  adjustments after the model (y' = curve(clamp(gain*y + offset, min, max))):\n");
    for (const std::string& line : adjusted) std::printf("    %s\n", line.c_str());
  }
}

void run_info(const InfoOptions& options, const GlobalOptions& global) {
  if (is_model_file(options.path)) {
    if (!global.quiet) print_model_info(options.path);
    return;
  }
  if (rig::is_builtin_sequence(options.path)) {
    const retarget::Sequence sequence = rig::load_sequence(options.path);
    if (!global.quiet) print_sequence_info(options.path, sequence);
    return;
  }
  // Built-in rigs and OBJ folders are not files: rig/ describes them.
  std::error_code error;
  if ((options.path.rfind("builtin:", 0) == 0 ||
       std::filesystem::is_directory(options.path, error)) &&
      print_mesh_or_rig_info(options.path, global, options.data_root)) {
    return;
  }
  const retarget::SequenceFormat format = retarget::sniff_sequence_format(options.path);
  if (format == retarget::SequenceFormat::kUnknown) {
    if (print_mesh_or_rig_info(options.path, global, options.data_root)) return;
    throw retarget::InputError(options.path, 0, 0,
                               "not a sequence, mesh or rig: expected a .csv (generic, Live Link "
                               "Face or OpenFace), a Maya .anim, an Audio2Face or MediaPipe "
                               "JSON, a mesh (.obj, .ply) or a rig");
  }
  const retarget::Sequence sequence = rig::load_sequence(options.path, options.read);
  if (!global.quiet) print_sequence_info(options.path, sequence);
}

void run_convert(const ConvertOptions& options, const GlobalOptions& global) {
  namespace fs = std::filesystem;
  std::error_code error;
  if (fs::exists(options.output, error) && fs::equivalent(options.input, options.output, error)) {
    throw UsageError(options.output +
                     ": the output is the input file; inputs are never overwritten");
  }
  const retarget::Sequence sequence = load_source_sequence(options.input, options.read, global);
  retarget::WriteOptions write_options;
  write_options.node = options.node;
  write_options.drop_invalid = options.drop_invalid;
  write_options.channels = options.channels;
  const retarget::Sequence picked = retarget::select_for_writing(sequence, write_options);
  retarget::write_sequence(sequence, options.output, write_options);
  if (!global.quiet) {
    const int dropped = options.drop_invalid ? sequence.num_frames() - picked.num_frames() : 0;
    const int kept_invalid = picked.num_frames() - picked.num_valid();
    std::string note;
    if (dropped > 0) {
      note = " (" + std::to_string(dropped) + " invalid frames dropped)";
    } else if (kept_invalid > 0) {
      note = " (" + std::to_string(kept_invalid) + " invalid frames kept with values 0)";
    }
    std::printf("%s -> %s: %d frames x %d channels at %g fps%s\n", options.input.c_str(),
                options.output.c_str(), picked.num_frames(), picked.num_channels(), picked.fps,
                note.c_str());
  }
}

}  // namespace

void add_sequence_commands(CLI::App& app, const GlobalOptions& global) {
  {
    auto info_options = std::make_shared<InfoOptions>();
    CLI::App* info = app.add_subcommand(
        "info",
        "Describe a file. For a sequence (generic CSV, Live Link Face CSV, Maya .anim, "
        "Audio2Face JSON, OpenFace CSV, MediaPipe JSON): format, "
        "frames, valid frames, channels, frame rate, duration and each channel's min / max / "
        "mean over the valid frames. For a mesh or a rig: its summary. For a model file "
        "(retarget --model-out): its method and each output's map as a readable line.");
    info->add_option("FILE", info_options->path, "The file to describe (or builtin:performance)")
        ->required();
    add_source_flags(info, info_options->read);
    info->add_option("--from-node", info_options->read.node,
                     ".anim input: read only this node's curves");
    info->add_option("--data-root", info_options->data_root,
                     "Folder for data: paths in rig descriptions (default $RIGMAP_DATA_ROOT or "
                     "../shared/data)");
    info->callback([info_options, &global]() { run_info(*info_options, global); });
  }
  {
    auto convert_options = std::make_shared<ConvertOptions>();
    CLI::App* convert = app.add_subcommand(
        "convert",
        "Convert a sequence between formats, by extension: IN is any sequence rigmap reads "
        "(generic or Live Link Face CSV, Maya .anim, Audio2Face JSON, OpenFace CSV, MediaPipe "
        "JSON); OUT is .csv (a frame column, then the channels, and a valid column "
        "when invalid frames are kept) or .anim (one curve per channel, keys per frame, timeUnit "
        "from the frame rate). OUT is written under a temporary name and renamed when complete.");
    convert->add_option("IN", convert_options->input, "Input sequence")->required();
    convert->add_option("OUT", convert_options->output, "Output file (.csv or .anim)")->required();
    convert->add_option("--node", convert_options->node,
                        ".anim output: the node the curves belong to (default rig); a channel "
                        "named node.attribute keeps its own node");
    convert->add_option("--from-node", convert_options->read.node,
                        ".anim input: read only this node's curves (channel names are then the "
                        "attribute names)");
    // --fps also sets the timeUnit of .anim output (24 film, 30 ntsc, 60 ntscf, N -> Nfps).
    add_source_flags(convert, convert_options->read);
    auto* drop = convert->add_flag("--drop-invalid", convert_options->drop_invalid,
                                   "Leave out frames marked invalid (Live Link Face rows where "
                                   "tracking was lost)");
    auto* keep = convert->add_flag("--keep-invalid", convert_options->keep_invalid,
                                   "Keep frames marked invalid, values 0 (the default); a CSV "
                                   "output marks them in its valid column");
    drop->excludes(keep);
    convert
        ->add_option("--channels", convert_options->channels,
                     "Write only these channels, in this order (comma-separated; exact names, "
                     "or names in another convention: eyeBlink_L finds EyeBlinkLeft)")
        ->delimiter(',');
    convert->callback([convert_options, &global]() { run_convert(*convert_options, global); });
  }
}

}  // namespace cli
