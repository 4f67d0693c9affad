#include "pipeline/global.h"

#include <cstdlib>
#include <filesystem>

namespace pipeline {

std::string data_root_or_default(const std::string& given) {
  if (!given.empty()) return given;
  if (const char* env = std::getenv("RIGMAP_DATA_ROOT")) return env;
  std::error_code ec;
  if (std::filesystem::is_directory("../shared/data", ec)) return "../shared/data";
  return "";
}

}  // namespace pipeline
