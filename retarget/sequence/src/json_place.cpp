#include "sequence/json_place.h"

#include <algorithm>

#include "json_cursor.h"
#include "sequence/error.h"

namespace retarget {

JsonPlace json_byte_place(std::string_view text, std::size_t byte) {
  const std::size_t at = std::min(byte, text.size());
  JsonPlace place{1, 1};
  for (std::size_t i = 0; i + 1 < at; ++i) {
    if (text[i] == '\n') {
      ++place.line;
      place.column = 1;
    } else {
      ++place.column;
    }
  }
  return place;
}

JsonPlace json_place(std::string_view text, const std::vector<std::string>& path) {
  try {
    detail::JsonCursor cursor(text, "");
    for (const std::string& step : path) {
      if (cursor.peek() == '{') {
        cursor.begin_object(step);
        std::string key;
        bool found = false;
        while (cursor.next_key(key)) {
          if (key == step) {
            found = true;
            break;
          }
          cursor.skip_value();
        }
        if (!found) return {};
      } else if (cursor.peek() == '[') {
        cursor.begin_array(step);
        const long index = std::stol(step);
        long i = 0;
        bool found = false;
        while (cursor.next_item()) {
          if (i++ == index) {
            found = true;
            break;
          }
          cursor.skip_value();
        }
        if (!found) return {};
      } else {
        return {};
      }
    }
    return {cursor.line(), cursor.column()};
  } catch (const std::exception&) {  // not JSON, or an index that is not a number
    return {};
  }
}

}  // namespace retarget
