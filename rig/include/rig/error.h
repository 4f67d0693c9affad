#pragma once
// The error type of rig/: a bad mesh, rig description or parameter. Names the file and the
// place in it (a JSON key path such as "controls[3].drives[0].shape", or a 1-based line), what was
// found and what was expected. cli/ maps it to exit status 2.

#include <stdexcept>
#include <string>
#include <utility>

namespace rig {

class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::string where, const std::string& message)
      : std::runtime_error(format(file, where, message)),
        file_(std::move(file)),
        where_(std::move(where)) {}
  explicit InputError(const std::string& message) : InputError("", "", message) {}

  const std::string& file() const { return file_; }
  const std::string& where() const { return where_; }

 private:
  static std::string format(const std::string& file, const std::string& where,
                            const std::string& message) {
    std::string s = file;
    if (!where.empty()) s += (s.empty() ? "" : ": ") + where;
    return s.empty() ? message : s + ": " + message;
  }
  std::string file_;
  std::string where_;
};

}  // namespace rig
