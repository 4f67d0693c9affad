#include "manifest.h"

#include <algorithm>
#include <filesystem>

#include "rigmap/atomic_file.h"
#include "sha256.h"

namespace cli {
namespace fs = std::filesystem;

Manifest::Manifest(std::string command) {
  json_["rigmap_version"] = RIGMAP_VERSION;
  json_["command"] = std::move(command);
  json_["inputs"] = nlohmann::json::array();
  json_["outputs"] = nlohmann::json::array();
}

void Manifest::add_input(const std::string& role, const std::string& path) {
  nlohmann::json entry = {{"role", role}, {"path", path}};
  if (path.rfind("builtin:", 0) != 0) {
    std::error_code ec;
    if (fs::is_regular_file(path, ec)) {
      entry["bytes"] = fs::file_size(path, ec);
      entry["sha256"] = sha256_file(path);
    } else if (fs::is_directory(path, ec)) {
      // A folder input (an OBJ blendshape set): every file in it, in name order.
      std::vector<fs::path> files;
      for (const auto& e : fs::directory_iterator(path)) {
        if (e.is_regular_file()) files.push_back(e.path());
      }
      std::sort(files.begin(), files.end());
      nlohmann::json list = nlohmann::json::array();
      for (const auto& f : files) {
        list.push_back({{"name", f.filename().string()},
                        {"bytes", fs::file_size(f, ec)},
                        {"sha256", sha256_file(f.string())}});
      }
      entry["files"] = std::move(list);
    }
  }
  json_["inputs"].push_back(std::move(entry));
}

void Manifest::add_output(const std::string& path, const std::string& relative_to) {
  std::error_code ec;
  const std::string shown =
      relative_to.empty() ? path : fs::relative(path, relative_to, ec).generic_string();
  json_["outputs"].push_back(
      {{"path", shown}, {"bytes", fs::file_size(path, ec)}, {"sha256", sha256_file(path)}});
}

void Manifest::set(const std::string& key, nlohmann::json value) { json_[key] = std::move(value); }

void Manifest::write(const std::string& path) const {
  rigmap::AtomicFile file(path);
  file.stream() << json_.dump(2) << '\n';
  file.commit();
}

}  // namespace cli
