#pragma once
// What the commands that read a performance and write a track share: reading a source, and the
// check of an output track's name before any work.

#include <string>
#include <vector>

#include "pipeline/global.h"
#include "sequence/sequence.h"
#include "sequence/sequence_io.h"

namespace pipeline {

// rig::load_sequence(spec, read), saying on stderr (unless --quiet) what the scale rule did:
// the sequence's notes that start "scale: ".
retarget::Sequence load_source_sequence(const std::string& spec, const retarget::ReadOptions& read,
                                        const GlobalOptions& global);

// A track output (`option` names the flag, e.g. "-o"): .csv or .anim, and not one of `inputs`
// (inputs are never overwritten). UsageError (exit 2) before any work.
void check_track_output(const std::string& path, const std::vector<std::string>& inputs,
                        const char* option);

}  // namespace pipeline
