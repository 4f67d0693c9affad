#pragma once
// Private to the sequence library: a pull reader of JSON text (RFC 8259) for the tracker formats
// (Audio2Face, MediaPipe). The reader walks the document token by token, so that a weight matrix
// of a long take is read straight into the sequence (no tree of values in between), and every
// error names the line and column of the token it is about. Strict JSON: no comments, no
// trailing commas, no NaN; nesting deeper than kMaxDepth is refused (a hostile file cannot
// exhaust the stack).

#include <string>
#include <string_view>

namespace retarget::detail {

class JsonCursor {
 public:
  static constexpr int kMaxDepth = 64;

  // `file` names the text in errors. A UTF-8 byte order mark at the start is skipped.
  JsonCursor(std::string_view text, std::string file);

  // What the next value is: '{', '[', '"' (string), '0' (number), 't'/'f' (true/false), 'n'
  // (null), or 0 at the end of the text. Skips white space first.
  char peek();
  bool at_end() { return peek() == 0; }

  // Objects: begin_object() consumes '{'; next_key() returns false at the closing '}' (consumed)
  // and otherwise reads the key and the ':' that follows it.
  void begin_object(const std::string& what);
  bool next_key(std::string& key);
  // Arrays: begin_array() consumes '['; next_item() returns false at the closing ']' (consumed)
  // and otherwise leaves the cursor on the item.
  void begin_array(const std::string& what);
  bool next_item();

  double number(const std::string& what);      // a finite number
  long long integer(const std::string& what);  // a number with an integral value, |v| < 2^53
  std::string string(const std::string& what);
  void skip_value();  // any value, nested ones included

  // Line and column (1-based) of the next token.
  int line();
  int column();
  // Throws InputError(file, line, column of the next token, message).
  [[noreturn]] void fail(const std::string& message);
  [[noreturn]] void fail_at(int line, int column, const std::string& message) const;
  const std::string& file() const { return file_; }

 private:
  void skip_space();
  [[noreturn]] void expected(const std::string& what, const char* kind);
  std::string found();  // what the next token is, for messages
  void close_nested();
  void enter();

  std::string_view text_;
  std::string file_;
  size_t pos_ = 0;
  int line_ = 1;
  size_t line_start_ = 0;  // offset of the current line's first character
  int depth_ = 0;
  // After an item or a member: the next item/key needs a ',' first.
  bool need_comma_[kMaxDepth + 1] = {};
};

}  // namespace retarget::detail
