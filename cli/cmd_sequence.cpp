// rigmap subcommands: info, convert.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>

#include "commands.h"
#include "retarget/anim.h"
#include "retarget/error.h"
#include "retarget/livelinkface.h"
#include "retarget/sequence_io.h"
#include "rig/sequence_source.h"

namespace cli {

namespace {

struct InfoOptions {
  std::string path;
  double fps = 0;
  std::string node;
};

struct ConvertOptions {
  std::string input, output;
  double fps = 0;
  std::string node = "rig";
  std::string from_node;
  bool drop_invalid = false, keep_invalid = false;
  std::vector<std::string> channels;
};

void print_sequence_info(const std::string& path, const retarget::Sequence& s) {
  std::printf("%s\n", path.c_str());
  std::printf("  format:       %s\n", retarget::describe_format(s.format).c_str());
  const int n = s.num_frames();
  if (n > 0) {
    const int64_t first = s.frames.front(), last = s.frames.back();
    const int64_t missing = (last - first + 1) - n;
    std::printf(
        "  frames:       %d (frame %lld to %lld%s)\n", n, static_cast<long long>(first),
        static_cast<long long>(last),
        missing > 0 ? (", " + std::to_string(missing) + " missing in between").c_str() : "");
  } else {
    std::printf("  frames:       0\n");
  }
  const int invalid = n - s.num_valid();
  if (invalid > 0) {
    std::printf("  valid frames: %d (%d marked invalid: tracking lost)\n", s.num_valid(), invalid);
  } else {
    std::printf("  valid frames: %d (all)\n", s.num_valid());
  }
  std::printf("  channels:     %d\n", s.num_channels());
  std::printf("  frame rate:   %g fps\n", s.fps);
  if (n > 0) {
    const double duration = static_cast<double>(s.frames.back() - s.frames.front() + 1) / s.fps;
    std::printf("  duration:     %.3f s (%lld frame periods)\n", duration,
                static_cast<long long>(s.frames.back() - s.frames.front() + 1));
  }
  if (!s.timecodes.empty()) {
    std::printf("  timecodes:    %s to %s\n",
                retarget::format_livelinkface_timecode(s.timecodes.front()).c_str(),
                retarget::format_livelinkface_timecode(s.timecodes.back()).c_str());
  }
  for (const std::string& note : s.notes) std::printf("  note:         %s\n", note.c_str());
  size_t width = 7;
  for (const std::string& c : s.channels) width = std::max(width, c.size());
  std::printf("  %-*s %14s %14s %14s   (over valid frames)\n", static_cast<int>(width), "channel",
              "min", "max", "mean");
  for (int j = 0; j < s.num_channels(); ++j) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo, sum = 0;
    int count = 0;
    for (int r = 0; r < n; ++r) {
      if (!s.is_valid(r)) continue;
      const double v = s.values(r, j);
      lo = std::min(lo, v);
      hi = std::max(hi, v);
      sum += v;
      ++count;
    }
    if (count == 0) {
      std::printf("  %-*s %14s %14s %14s\n", static_cast<int>(width), s.channels[j].c_str(), "-",
                  "-", "-");
    } else {
      std::printf("  %-*s %14.6g %14.6g %14.6g\n", static_cast<int>(width), s.channels[j].c_str(),
                  lo, hi, sum / count);
    }
  }
}

void run_info(const InfoOptions& o, const GlobalOptions& global) {
  if (rig::is_builtin_sequence(o.path)) {
    const retarget::Sequence s = rig::load_sequence(o.path);
    if (!global.quiet) print_sequence_info(o.path, s);
    return;
  }
  // Built-in rigs and OBJ folders are not files: rig/ describes them.
  std::error_code ec;
  if ((o.path.rfind("builtin:", 0) == 0 || std::filesystem::is_directory(o.path, ec)) &&
      print_mesh_or_rig_info(o.path, global)) {
    return;
  }
  const retarget::SequenceFormat format = retarget::sniff_sequence_format(o.path);
  if (format == retarget::SequenceFormat::kUnknown) {
    if (print_mesh_or_rig_info(o.path, global)) return;
    throw retarget::InputError(o.path, 0, 0,
                               "not a sequence, mesh or rig: expected a .csv (generic or Live "
                               "Link Face), a Maya .anim, a mesh (.obj, .ply) or a rig");
  }
  retarget::ReadOptions ro;
  ro.fps = o.fps;
  ro.node = o.node;
  const retarget::Sequence s = rig::load_sequence(o.path, ro);
  if (!global.quiet) print_sequence_info(o.path, s);
}

void run_convert(const ConvertOptions& o, const GlobalOptions& global) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(o.output, ec) && fs::equivalent(o.input, o.output, ec)) {
    throw UsageError(o.output + ": the output is the input file; inputs are never overwritten");
  }
  retarget::ReadOptions ro;
  ro.fps = o.fps;
  ro.node = o.from_node;
  const retarget::Sequence s = rig::load_sequence(o.input, ro);
  retarget::WriteOptions wo;
  wo.node = o.node;
  wo.drop_invalid = o.drop_invalid;
  wo.channels = o.channels;
  const retarget::Sequence picked = retarget::select_for_writing(s, wo);
  retarget::write_sequence(s, o.output, wo);
  if (!global.quiet) {
    const int dropped = o.drop_invalid ? s.num_frames() - picked.num_frames() : 0;
    std::printf("%s -> %s: %d frames x %d channels at %g fps%s\n", o.input.c_str(),
                o.output.c_str(), picked.num_frames(), picked.num_channels(), picked.fps,
                dropped > 0
                    ? (" (" + std::to_string(dropped) + " invalid frames dropped)").c_str()
                    : (picked.num_valid() < picked.num_frames()
                           ? (" (" + std::to_string(picked.num_frames() - picked.num_valid()) +
                              " invalid frames kept with values 0)")
                                 .c_str()
                           : ""));
  }
}

}  // namespace

void add_sequence_commands(CLI::App& app, const GlobalOptions& global) {
  {
    auto opt = std::make_shared<InfoOptions>();
    CLI::App* info = app.add_subcommand(
        "info",
        "Describe a file. For a sequence (generic CSV, Live Link Face CSV, Maya .anim): format, "
        "frames, valid frames, channels, frame rate, duration and each channel's min / max / "
        "mean over the valid frames. For a mesh or a rig: its summary.");
    info->add_option("FILE", opt->path, "The file to describe (or builtin:performance)")
        ->required();
    info->add_option("--fps", opt->fps,
                     "Frame rate of the sequence: generic CSV carries none (default 30); for Live "
                     "Link Face and .anim it overrides the inferred / declared rate")
        ->check(CLI::PositiveNumber);
    info->add_option("--from-node", opt->node, ".anim input: read only this node's curves");
    info->callback([opt, &global]() { run_info(*opt, global); });
  }
  {
    auto opt = std::make_shared<ConvertOptions>();
    CLI::App* convert = app.add_subcommand(
        "convert",
        "Convert a sequence between formats, by extension: IN is a generic CSV, a Live Link Face "
        "CSV or a Maya .anim; OUT is .csv (a frame column, then the channels, and a valid column "
        "when invalid frames are kept) or .anim (one curve per channel, keys per frame, timeUnit "
        "from the frame rate). OUT is written under a temporary name and renamed when complete.");
    convert->add_option("IN", opt->input, "Input sequence")->required();
    convert->add_option("OUT", opt->output, "Output file (.csv or .anim)")->required();
    convert->add_option("--node", opt->node,
                        ".anim output: the node the curves belong to (default rig); a channel "
                        "named node.attribute keeps its own node");
    convert->add_option("--from-node", opt->from_node,
                        ".anim input: read only this node's curves (channel names are then the "
                        "attribute names)");
    convert
        ->add_option("--fps", opt->fps,
                     "Frame rate: generic CSV input carries none (default 30); for Live Link "
                     "Face and .anim input it overrides the inferred / declared rate. Sets the "
                     "timeUnit of .anim output (24 film, 30 ntsc, 60 ntscf, N -> Nfps)")
        ->check(CLI::PositiveNumber);
    auto* drop = convert->add_flag("--drop-invalid", opt->drop_invalid,
                                   "Leave out frames marked invalid (Live Link Face rows where "
                                   "tracking was lost)");
    auto* keep = convert->add_flag("--keep-invalid", opt->keep_invalid,
                                   "Keep frames marked invalid, values 0 (the default); a CSV "
                                   "output marks them in its valid column");
    drop->excludes(keep);
    convert
        ->add_option("--channels", opt->channels,
                     "Write only these channels, in this order (comma-separated; exact names, "
                     "or names in another convention: eyeBlink_L finds EyeBlinkLeft)")
        ->delimiter(',');
    convert->callback([opt, &global]() { run_convert(*opt, global); });
  }
}

}  // namespace cli
