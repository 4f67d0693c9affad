#pragma once
// What the commands that read a performance and write a track share: the flags for reading a
// source, and the check of an output track's name before any work.

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "commands.h"
#include "sequence/sequence.h"
#include "sequence/sequence_io.h"

namespace cli {

// The one set of flags for reading a source (docs/sequences.md, "Options for reading a source"):
//   --fps F               the frame rate where the file does not say (generic CSV: default 30),
//                         or an override of the inferred / declared one
//   --scale auto|F        the value scale of the shape channels (retarget::apply_scale); `read`
//                         starts at auto, the command line's default
//   --min-confidence C    OpenFace: rows below it are invalid frames (default 0.8)
//   --face ID             OpenFace: the face_id to read (default: the first row's)
void add_source_flags(CLI::App* cmd, retarget::ReadOptions& read);

// rig::load_sequence(spec, read), saying on stderr (unless --quiet) what the scale rule did:
// the sequence's notes that start "scale: ".
retarget::Sequence load_source_sequence(const std::string& spec, const retarget::ReadOptions& read,
                                        const GlobalOptions& global);

// A track output (`option` names the flag, e.g. "-o"): .csv or .anim, and not one of `inputs`
// (inputs are never overwritten). UsageError (exit 2) before any work.
void check_track_output(const std::string& path, const std::vector<std::string>& inputs,
                        const char* option);

}  // namespace cli
