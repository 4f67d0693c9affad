#pragma once
// The error type of retarget/: bad outside data or bad options. It names the file (or the option),
// the 1-based line and column where they apply (0 when they do not), and says what was found and
// what was expected. cli/ maps it to exit status 2. Programmer contracts are asserts, not this.

#include <stdexcept>
#include <string>
#include <utility>

namespace retarget {

class InputError : public std::runtime_error {
 public:
  InputError(std::string file, int line, int column, const std::string& message)
      : std::runtime_error(format(file, line, column, message)),
        file_(std::move(file)),
        line_(line),
        column_(column) {}
  explicit InputError(const std::string& message) : InputError("", 0, 0, message) {}

  const std::string& file() const { return file_; }
  int line() const { return line_; }
  int column() const { return column_; }

 private:
  static std::string format(const std::string& file, int line, int column,
                            const std::string& message) {
    std::string s = file;
    if (line > 0) s += ":" + std::to_string(line);
    if (column > 0) s += ":" + std::to_string(column);
    return s.empty() ? message : s + ": " + message;
  }
  std::string file_;
  int line_;
  int column_;
};

}  // namespace retarget
