#pragma once
// manifest.json, written next to the outputs of every run: the inputs with their sizes and
// SHA-256, the rigmap version, the options, the renderer string and what was written.

#include <nlohmann/json.hpp>
#include <string>

namespace pipeline {

class Manifest {
 public:
  explicit Manifest(std::string command);
  // Records a file read by the run (size and SHA-256). "builtin:" specs are recorded as they are.
  void add_input(const std::string& role, const std::string& path);
  // Records a file the run wrote (size and SHA-256), relative to `relative_to` when given.
  void add_output(const std::string& path, const std::string& relative_to = "");
  void set(const std::string& key, nlohmann::json value);
  const nlohmann::json& json() const { return json_; }
  // Writes the manifest atomically (temporary name, then rename).
  void write(const std::string& path) const;

 private:
  nlohmann::json json_;
};

}  // namespace pipeline
