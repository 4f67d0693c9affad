#include "anim_tokens.h"

namespace retarget::anim_detail {

std::vector<Token> tokenize(const std::string& text) {
  std::vector<Token> tokens;
  int line = 1, column = 1;
  size_t i = 0;
  const size_t n = text.size();
  while (i < n) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      column = 1;
      ++i;
      continue;
    }
    if (c == ' ' || c == '\t' || c == '\r') {
      ++i;
      ++column;
      continue;
    }
    if ((c == '/' && i + 1 < n && text[i + 1] == '/') || c == '#') {  // both comment the line
      while (i < n && text[i] != '\n') ++i;
      continue;
    }
    if (c == ';' || c == '{' || c == '}') {
      tokens.push_back({std::string(1, c), line, column});
      ++i;
      ++column;
      continue;
    }
    const size_t start = i;
    const int start_column = column;
    while (i < n) {
      const char d = text[i];
      if (d == ' ' || d == '\t' || d == '\r' || d == '\n' || d == ';' || d == '{' || d == '}')
        break;
      if ((d == '/' && i + 1 < n && text[i + 1] == '/') || d == '#') break;
      ++i;
      ++column;
    }
    tokens.push_back({text.substr(start, i - start), line, start_column});
  }
  return tokens;
}

}  // namespace retarget::anim_detail
