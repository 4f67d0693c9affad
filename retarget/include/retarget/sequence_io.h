#pragma once
// Reading and writing sequences in every format users bring: generic CSV, Live Link Face CSV,
// Maya ASCII .anim. Format by content (Live Link Face's header) and by extension.

#include <string>
#include <vector>

#include "retarget/sequence.h"

namespace retarget {

struct ReadOptions {
  double fps = 0.0;  // frame rate for formats that carry none (generic CSV); 0 = 30
};

struct WriteOptions {
  std::string node = "rig";            // .anim: the node the curves belong to
  bool drop_invalid = false;           // leave out frames marked invalid
  std::vector<std::string> channels;   // write only these channels (empty = all)
};

// Reads a sequence; throws InputError naming the file, line and column on bad input.
Sequence read_sequence(const std::string& path, const ReadOptions& options = {});

// Writes by extension (.csv, .anim) under a temporary name, renamed when complete.
void write_sequence(const Sequence& sequence, const std::string& path,
                    const WriteOptions& options = {});

}  // namespace retarget
