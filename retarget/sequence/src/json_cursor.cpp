#include "json_cursor.h"

#include <charconv>
#include <cmath>
#include <cstdint>

#include "sequence/error.h"
#include "text_input.h"

namespace retarget::detail {

JsonCursor::JsonCursor(std::string_view text, std::string file)
    : text_(text), file_(std::move(file)) {
  if (text_.compare(0, 3, "\xEF\xBB\xBF") == 0) pos_ = line_start_ = 3;
}

void JsonCursor::skip_space() {
  while (pos_ < text_.size()) {
    const char c = text_[pos_];
    if (c == '\n') {
      ++line_;
      line_start_ = pos_ + 1;
    } else if (c != ' ' && c != '\t' && c != '\r') {
      return;
    }
    ++pos_;
  }
}

char JsonCursor::peek() {
  skip_space();
  if (pos_ >= text_.size()) return 0;
  const char c = text_[pos_];
  if (c == '-' || (c >= '0' && c <= '9')) return '0';
  return c;
}

int JsonCursor::line() {
  skip_space();
  return line_;
}

int JsonCursor::column() {
  skip_space();
  return static_cast<int>(pos_ - line_start_) + 1;
}

void JsonCursor::fail(const std::string& message) { fail_at(line(), column(), message); }

void JsonCursor::fail_at(int line, int column, const std::string& message) const {
  throw InputError(file_, line, column, message);
}

std::string JsonCursor::found() {
  switch (peek()) {
    case 0:
      return "the end of the file";
    case '{':
      return "an object";
    case '[':
      return "an array";
    case '"':
      return "a string";
    case '0':
      return "a number";
    case 't':
    case 'f':
      return "true/false";
    case 'n':
      return "null";
    default:
      return quote(std::string_view(&text_[pos_], 1));
  }
}

void JsonCursor::expected(const std::string& what, const char* kind) {
  fail(what + ": expected " + kind + ", found " + found());
}

void JsonCursor::enter() {
  if (depth_ >= kMaxDepth) {
    fail("nested deeper than " + std::to_string(kMaxDepth) + " levels, expected a flatter file");
  }
  ++depth_;
  need_comma_[depth_] = false;
}

void JsonCursor::close_nested() {
  ++pos_;
  --depth_;
}

void JsonCursor::begin_object(const std::string& what) {
  if (peek() != '{') expected(what, "an object");
  enter();
  ++pos_;
}

void JsonCursor::begin_array(const std::string& what) {
  if (peek() != '[') expected(what, "an array");
  enter();
  ++pos_;
}

bool JsonCursor::next_item() {
  const char c = peek();
  if (c == ']') {
    close_nested();
    return false;
  }
  if (need_comma_[depth_]) {
    if (c != ',') fail("expected ',' or ']' after an array item, found " + found());
    ++pos_;
    if (peek() == ']') fail("trailing ',' before ']', expected another item");
  }
  need_comma_[depth_] = true;
  return true;
}

bool JsonCursor::next_key(std::string& key) {
  const char c = peek();
  if (c == '}') {
    close_nested();
    return false;
  }
  if (need_comma_[depth_]) {
    if (c != ',') fail("expected ',' or '}' after an object member, found " + found());
    ++pos_;
    if (peek() == '}') fail("trailing ',' before '}', expected another member");
  }
  need_comma_[depth_] = true;
  key = string("object key");
  if (peek() != ':') fail("expected ':' after the key " + quote(key) + ", found " + found());
  ++pos_;
  return true;
}

namespace {

void append_utf8(std::string& out, uint32_t cp) {
  if (cp < 0x80) {
    out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    out += static_cast<char>(0xC0 | (cp >> 6));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    out += static_cast<char>(0xE0 | (cp >> 12));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | (cp >> 18));
    out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  }
}

bool hex4(std::string_view s, uint32_t& out) {
  if (s.size() < 4) return false;
  out = 0;
  for (int i = 0; i < 4; ++i) {
    const char c = s[i];
    out <<= 4;
    if (c >= '0' && c <= '9') {
      out |= static_cast<uint32_t>(c - '0');
    } else if (c >= 'a' && c <= 'f') {
      out |= static_cast<uint32_t>(c - 'a' + 10);
    } else if (c >= 'A' && c <= 'F') {
      out |= static_cast<uint32_t>(c - 'A' + 10);
    } else {
      return false;
    }
  }
  return true;
}

}  // namespace

std::string JsonCursor::string(const std::string& what) {
  if (peek() != '"') expected(what, "a string");
  const int start_line = line_, start_column = column();
  ++pos_;
  std::string out;
  while (true) {
    if (pos_ >= text_.size()) {
      fail_at(start_line, start_column, what + ": the string is not closed before the end");
    }
    const char c = text_[pos_];
    if (c == '"') {
      ++pos_;
      return out;
    }
    if (static_cast<unsigned char>(c) < 0x20) {
      fail_at(line_, static_cast<int>(pos_ - line_start_) + 1,
              what + ": a control character (or line break) inside a string, expected \\n etc.");
    }
    if (c != '\\') {
      out += c;
      ++pos_;
      continue;
    }
    const int escape_column = static_cast<int>(pos_ - line_start_) + 1;
    if (pos_ + 1 >= text_.size()) fail_at(line_, escape_column, what + ": the string ends in '\\'");
    const char e = text_[pos_ + 1];
    pos_ += 2;
    switch (e) {
      case '"':
      case '\\':
      case '/':
        out += e;
        break;
      case 'b':
        out += '\b';
        break;
      case 'f':
        out += '\f';
        break;
      case 'n':
        out += '\n';
        break;
      case 'r':
        out += '\r';
        break;
      case 't':
        out += '\t';
        break;
      case 'u': {
        uint32_t cp;
        if (!hex4(text_.substr(pos_), cp)) {
          fail_at(line_, escape_column, what + ": \\u must be followed by 4 hex digits");
        }
        pos_ += 4;
        if (cp >= 0xD800 && cp <= 0xDBFF) {
          uint32_t low;
          if (text_.compare(pos_, 2, "\\u") != 0 || !hex4(text_.substr(pos_ + 2), low) ||
              low < 0xDC00 || low > 0xDFFF) {
            fail_at(line_, escape_column, what + ": a lone UTF-16 surrogate in a \\u escape");
          }
          pos_ += 6;
          cp = 0x10000 + ((cp - 0xD800) << 10) + (low - 0xDC00);
        } else if (cp >= 0xDC00 && cp <= 0xDFFF) {
          fail_at(line_, escape_column, what + ": a lone UTF-16 surrogate in a \\u escape");
        }
        append_utf8(out, cp);
        break;
      }
      default:
        fail_at(line_, escape_column,
                what + ": unknown escape '\\" + std::string(1, e) + "' in a string");
    }
  }
}

double JsonCursor::number(const std::string& what) {
  if (peek() != '0') {
    // NaN / Infinity are not JSON, but some writers emit them: say so.
    if (text_.compare(pos_, 3, "NaN") == 0 || text_.compare(pos_, 8, "Infinity") == 0) {
      fail(what + ": found " + quote(text_.substr(pos_, 8)) +
           " (not finite, and not JSON), expected a finite number");
    }
    expected(what, "a number");
  }
  // -?(0|[1-9][0-9]*)(.[0-9]+)?([eE][+-]?[0-9]+)?
  size_t end = pos_;
  auto digits = [&] {
    const size_t from = end;
    while (end < text_.size() && text_[end] >= '0' && text_[end] <= '9') ++end;
    return end > from;
  };
  if (text_[end] == '-') ++end;
  bool ok = end < text_.size() && (text_[end] == '0' ? (++end, true) : digits());
  if (ok && end < text_.size() && text_[end] == '.') {
    ++end;
    ok = digits();
  }
  if (ok && end < text_.size() && (text_[end] == 'e' || text_[end] == 'E')) {
    ++end;
    if (end < text_.size() && (text_[end] == '+' || text_[end] == '-')) ++end;
    ok = digits();
  }
  const std::string_view token = text_.substr(pos_, end - pos_);
  if (!ok) fail(what + ": " + quote(token) + " is not a JSON number");
  double v = 0;
  const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), v);
  if (ec != std::errc() || ptr != token.data() + token.size() || !std::isfinite(v)) {
    fail(what + ": " + quote(token) + " is out of range, expected a finite number");
  }
  pos_ = end;
  return v;
}

long long JsonCursor::integer(const std::string& what) {
  const int l = line(), c = column();
  const double v = number(what);
  if (v != std::floor(v) || std::abs(v) >= 9007199254740992.0) {
    fail_at(l, c, what + ": found " + format_double(v) + ", expected an integer");
  }
  return static_cast<long long>(v);
}

void JsonCursor::skip_value() {
  switch (peek()) {
    case '{': {
      begin_object("value");
      std::string key;
      while (next_key(key)) skip_value();
      return;
    }
    case '[':
      begin_array("value");
      while (next_item()) skip_value();
      return;
    case '"':
      string("value");
      return;
    case '0':
      number("value");
      return;
    default:
      break;
  }
  for (const char* word : {"true", "false", "null"}) {
    const size_t n = std::char_traits<char>::length(word);
    if (text_.compare(pos_, n, word) == 0) {
      pos_ += n;
      return;
    }
  }
  expected("value", "a JSON value");
}

}  // namespace retarget::detail
