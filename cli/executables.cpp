#include "executables.h"

#include <filesystem>
#include <system_error>

namespace cli {

namespace fs = std::filesystem;

std::string this_executable() {
  std::error_code ec;
  return fs::read_symlink("/proc/self/exe", ec).string();
}

std::string render_part_executable() {
  return (fs::path(this_executable()).parent_path() / kRenderPartName).string();
}

std::string rigmap_executable() {
  const fs::path self = this_executable();
  if (self.filename() != kRenderPartName) return self.string();
  std::error_code ec;
  const fs::path light = self.parent_path() / "rigmap";
  return fs::is_regular_file(light, ec) ? light.string() : self.string();
}

}  // namespace cli
