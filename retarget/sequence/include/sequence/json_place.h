#pragma once
// Where things sit in a JSON text, for messages about a document that nlohmann-json read (it keeps
// no positions): the 1-based line and column of a byte offset (a parse error's e.byte), and of
// the value at a key path. Uses the sequence library's JSON pull reader.
//
//   json_place(text, {"mouth_open", "curve", "2"})   // the third item of "curve" in "mouth_open"

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace retarget {

struct JsonPlace {
  int line = 0;  // 0: not known
  int column = 0;
};

// The place of byte `byte` of `text` (past the end: the end). nlohmann's parse_error::byte counts
// from 1 and names the byte after the last one read; pass it as it is.
JsonPlace json_byte_place(std::string_view text, std::size_t byte);

// The place of the value at `path` (object keys, and array indices written in decimal) in `text`;
// {0, 0} when the text is not JSON or the path leads nowhere. An empty path: the top value.
JsonPlace json_place(std::string_view text, const std::vector<std::string>& path);

}  // namespace retarget
