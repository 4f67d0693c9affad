#include "pipeline/sequence_options.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "pipeline/report.h"
#include "rig/sequence_source.h"

namespace pipeline {

retarget::ReadOptions default_source_read() {
  retarget::ReadOptions options;
  options.scale = retarget::kAutoScale;
  return options;
}

retarget::Sequence load_source_sequence(const std::string& spec, const retarget::ReadOptions& read,
                                        const GlobalOptions& global) {
  retarget::Sequence sequence = rig::load_sequence(spec, read);
  for (const std::string& note : sequence.notes) {
    for (const char* what : {"scale: ", "mirror: ", "swap: "}) {
      if (note.rfind(what, 0) == 0) say(global, "rigmap: " + spec + ": " + note);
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

}  // namespace pipeline
