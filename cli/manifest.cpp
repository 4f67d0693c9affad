#include "manifest.h"

#include <algorithm>
#include <filesystem>

#include "base/atomic_file.h"
#include "base/sha256.h"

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
    std::error_code error;
    if (fs::is_regular_file(path, error)) {
      entry["bytes"] = fs::file_size(path, error);
      entry["sha256"] = rigmap::sha256_file(path);
    } else if (fs::is_directory(path, error)) {
      // A folder input (an OBJ blendshape set): every file in it, in name order.
      std::vector<fs::path> files;
      for (const auto& item : fs::directory_iterator(path)) {
        if (item.is_regular_file()) files.push_back(item.path());
      }
      std::sort(files.begin(), files.end());
      nlohmann::json list = nlohmann::json::array();
      for (const auto& file : files) {
        list.push_back({{"name", file.filename().string()},
                        {"bytes", fs::file_size(file, error)},
                        {"sha256", rigmap::sha256_file(file.string())}});
      }
      entry["files"] = std::move(list);
    }
  }
  json_["inputs"].push_back(std::move(entry));
}

void Manifest::add_output(const std::string& path, const std::string& relative_to) {
  std::error_code error;
  const std::string shown =
      relative_to.empty() ? path : fs::relative(path, relative_to, error).generic_string();
  json_["outputs"].push_back({{"path", shown},
                              {"bytes", fs::file_size(path, error)},
                              {"sha256", rigmap::sha256_file(path)}});
}

void Manifest::set(const std::string& key, nlohmann::json value) { json_[key] = std::move(value); }

void Manifest::write(const std::string& path) const {
  rigmap::AtomicFile file(path);
  file.stream() << json_.dump(2) << '\n';
  file.commit();
}

}  // namespace cli
