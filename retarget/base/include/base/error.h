#pragma once
// The one error hierarchy of rigmap. Every module throws these for conditions a user can cause;
// programmer contracts are asserts. cli/ maps InputError to exit status 2 and StageError (and any
// other std::exception) to exit status 3, whatever module raised it.
//
//   rigmap::Error        base of every error rigmap raises on purpose
//   ├── InputError       bad outside data or a bad option: names the file (or the option), the
//   │                    place in it (1-based line and column, or a JSON key path / frame / vertex
//   │                    such as "controls[3].drives[0].shape"), what was found and what was
//   │                    expected
//   └── StageError       a stage failed for a reason other than bad input (a write, a render, an
//                        encode)

#include <stdexcept>
#include <string>
#include <utility>

namespace rigmap {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class InputError : public Error {
 public:
  // A place given by line and column (0 when it does not apply).
  InputError(std::string file, int line, int column, const std::string& message)
      : Error(format(file, line, column, "", message)),
        file_(std::move(file)),
        line_(line),
        column_(column) {}
  // A place given by name: a JSON key path, "frame 12", "vertex 7", "channel JawOpen".
  InputError(std::string file, std::string where, const std::string& message)
      : Error(format(file, 0, 0, where, message)),
        file_(std::move(file)),
        where_(std::move(where)) {}
  explicit InputError(const std::string& message) : InputError("", 0, 0, message) {}

  const std::string& file() const { return file_; }
  int line() const { return line_; }
  int column() const { return column_; }
  const std::string& where() const { return where_; }

 private:
  static std::string format(const std::string& file, int line, int column, const std::string& where,
                            const std::string& message) {
    std::string s = file;
    if (line > 0) s += ":" + std::to_string(line);
    if (column > 0) s += ":" + std::to_string(column);
    if (!where.empty()) s += (s.empty() ? "" : ": ") + where;
    return s.empty() ? message : s + ": " + message;
  }
  std::string file_;
  int line_ = 0;
  int column_ = 0;
  std::string where_;
};

class StageError : public Error {
 public:
  using Error::Error;
};

}  // namespace rigmap
