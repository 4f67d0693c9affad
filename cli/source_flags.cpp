#include "source_flags.h"

#include "pipeline/sequence_options.h"
#include "sequence/handedness.h"

namespace cli {

void add_source_flags(CLI::App* cmd, retarget::ReadOptions& read) {
  cmd->add_option("--fps", read.fps,
                  "Frame rate of the source: generic CSV carries none (default 30); for the other "
                  "formats it overrides the inferred or declared rate (0: the file's)")
      ->check(CLI::NonNegativeNumber);
  read = pipeline::default_source_read();
  cmd->add_option_function<std::string>(
      "--scale",
      [&read](const std::string& text) { read.scale = retarget::parse_scale(text, "--scale"); },
      "Value scale of the source's shape channels (blendshapes, AU intensities; never head or "
      "eye angles): auto (default: 0-100 -> x0.01, OpenFace's 0-5 -> x0.2, 0-1 as written, "
      "with a note) or a factor");
  cmd->add_option("--min-confidence", read.min_confidence,
                  "OpenFace source: rows whose confidence is below this are invalid frames "
                  "(default 0.8)")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--face", read.face,
                  "OpenFace source with several faces: the face_id to read (default: the first "
                  "row's)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--mirror", read.mirror,
                "The source was recorded mirrored (a mirrored camera): trade every left/right "
                "channel pair and negate head and eye yaw and roll");
  cmd->add_option_function<std::vector<std::string>>(
         "--swap",
         [&read](const std::vector<std::string>& pairs) {
           for (const std::string& text : pairs) {
             read.swap.push_back(retarget::parse_channel_swap(text, "--swap"));
           }
         },
         "A,B: trade the values of two source channels, after --mirror (repeatable; e.g. "
         "MouthLeft,MouthRight, which the Live Link Face app is reported to swap)")
      ->allow_extra_args(false);
}

}  // namespace cli
