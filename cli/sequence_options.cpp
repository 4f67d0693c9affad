#include "sequence_options.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>

#include "commands.h"
#include "rig/sequence_source.h"

namespace cli {

void add_source_flags(CLI::App* cmd, retarget::ReadOptions& read) {
  cmd->add_option("--fps", read.fps,
                  "Frame rate of the source: generic CSV carries none (default 30); for the other "
                  "formats it overrides the inferred or declared rate (0: the file's)")
      ->check(CLI::NonNegativeNumber);
  read.scale = retarget::kAutoScale;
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
}

retarget::Sequence load_source_sequence(const std::string& spec, const retarget::ReadOptions& read,
                                        const GlobalOptions& global) {
  retarget::Sequence sequence = rig::load_sequence(spec, read);
  if (!global.quiet) {
    for (const std::string& note : sequence.notes) {
      if (note.rfind("scale: ", 0) == 0)
        std::fprintf(stderr, "rigmap: %s: %s\n", spec.c_str(), note.c_str());
    }
  }
  return sequence;
}

void check_track_output(const std::string& path, const std::vector<std::string>& inputs,
                        const char* option) {
  namespace fs = std::filesystem;
  std::string extension = fs::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension != ".csv" && extension != ".anim") {
    throw UsageError(std::string(option) + " " + path + ": found extension '" + extension +
                     "', expected .csv or .anim");
  }
  std::error_code error;
  for (const std::string& input : inputs) {
    if (fs::exists(path, error) && fs::equivalent(input, path, error)) {
      throw UsageError(path + ": the output is an input file; inputs are never overwritten");
    }
  }
}

}  // namespace cli
