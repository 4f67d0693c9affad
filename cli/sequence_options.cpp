#include "sequence_options.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "commands.h"

namespace cli {

void add_source_flags(CLI::App* cmd, retarget::ReadOptions& read) {
  cmd->add_option("--fps", read.fps, "Frame rate of the source (generic CSV: default 30)");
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
