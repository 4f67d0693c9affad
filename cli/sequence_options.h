#pragma once
// What the commands that read a performance and write a track share: the flags for reading a
// source, and the check of an output track's name before any work.

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "retarget/sequence_io.h"

namespace cli {

// --fps: the source's frame rate where the file does not say (generic CSV: default 30).
void add_source_flags(CLI::App* cmd, retarget::ReadOptions& read);

// A track output (`option` names the flag, e.g. "-o"): .csv or .anim, and not one of `inputs`
// (inputs are never overwritten). UsageError (exit 2) before any work.
void check_track_output(const std::string& path, const std::vector<std::string>& inputs,
                        const char* option);

}  // namespace cli
