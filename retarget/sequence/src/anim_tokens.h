#pragma once
// The .anim tokenizer and the statement reader the parser (anim_parser.cpp) walks: words with
// their line and column, grouped into statements that end in ';', '{' or '}'.

#include <string>
#include <vector>

#include "sequence/error.h"

namespace retarget::anim_detail {

struct Token {
  std::string text;  // a word, or one of ; { }
  int line = 0, column = 0;
};

// Words and the terminators ; { } of `text`, skipping white space and comments (// or #, to
// the end of the line).
std::vector<Token> tokenize(const std::string& text);

// A statement: words up to a terminator (';', '{' or '}'; '}' alone is a statement of no words).
struct Statement {
  std::vector<Token> words;
  Token end;     // the terminator; text empty at the end of the file
  int line = 0;  // line of the first token
};

class Parser {
 public:
  Parser(std::vector<Token> tokens, std::string file)
      : tokens_(std::move(tokens)), file_(std::move(file)) {}

  bool at_end() const { return pos_ >= tokens_.size(); }

  Statement next() {
    Statement s;
    s.line = at_end() ? last_line() : tokens_[pos_].line;
    while (!at_end()) {
      const Token& t = tokens_[pos_++];
      if (t.text == ";" || t.text == "{" || t.text == "}") {
        s.end = t;
        return s;
      }
      s.words.push_back(t);
    }
    return s;  // end.text empty: the file ended
  }
  Statement peek() {
    const size_t saved = pos_;
    Statement s = next();
    pos_ = saved;
    return s;
  }

  int last_line() const { return tokens_.empty() ? 0 : tokens_.back().line; }
  const std::string& file() const { return file_; }

  [[noreturn]] void fail(int line, int column, const std::string& message) const {
    throw InputError(file_, line, column, message);
  }

 private:
  std::vector<Token> tokens_;
  size_t pos_ = 0;
  std::string file_;
};

}  // namespace retarget::anim_detail
