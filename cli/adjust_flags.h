#pragma once
// --adjust and --adjustments (and apply's --clear-adjustments): the adjustments after the model
// (retarget/adjustments.h, docs/adjustments.md), for `retarget` and `apply`.

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "retarget/adjustments.h"

namespace cli {

struct AdjustFlags {
  std::vector<std::string> adjust;  // each --adjust, in order
  std::string file;                 // --adjustments
  bool clear = false;               // apply: start from no adjustments, not the model's
};

// `on_apply`: the help says how they combine with the model's, and --clear-adjustments is added.
void add_adjust_flags(CLI::App* cmd, AdjustFlags& flags, bool on_apply);

// The file's entries, then each --adjust's (a later one's keys win). Throws InputError naming the
// flag or the file, line and key.
retarget::AdjustmentSpec adjustment_spec(const AdjustFlags& flags);

}  // namespace cli
