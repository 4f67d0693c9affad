#pragma once
// What the commands that read a performance and write a track share: reading a source, and the
// check of an output track's name before any work.

#include <string>
#include <vector>

#include "pipeline/global.h"
#include "sequence/sequence.h"
#include "sequence/sequence_io.h"

namespace pipeline {

// How a source performance is read when nothing is said, by every front door (the commands'
// --fps / --scale / --min-confidence / --face, a job's source.*, rigmap.read_sequence): the
// shape channels' scale detected (retarget::kAutoScale: 0-100 -> x0.01, OpenFace's 0-5 -> x0.2,
// 0-1 as written), the file's own frame rate (generic CSV: 30), ReadOptions' other defaults.
retarget::ReadOptions default_source_read();

// rig::load_sequence(spec, read), saying on stderr (unless --quiet) what the scale rule did:
// the sequence's notes that start "scale: ".
retarget::Sequence load_source_sequence(const std::string& spec, const retarget::ReadOptions& read,
                                        const GlobalOptions& global);

// A track output (`option` names the flag, e.g. "-o"): .csv or .anim, and not one of `inputs`
// (inputs are never overwritten). UsageError (exit 2) before any work.
void check_track_output(const std::string& path, const std::vector<std::string>& inputs,
                        const char* option);

}  // namespace pipeline
