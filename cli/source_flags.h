#pragma once
// The flags of the commands that read a performance, into retarget::ReadOptions.

#include <CLI/CLI.hpp>

#include "sequence/sequence_io.h"

namespace cli {

// The one set of flags for reading a source (docs/sequences.md, "Options for reading a source"):
//   --fps F               the frame rate where the file does not say (generic CSV: default 30),
//                         or an override of the inferred / declared one
//   --scale auto|F        the value scale of the shape channels (retarget::apply_scale)
// `read` starts as pipeline::default_source_read(), the one default of every front door.
//   --min-confidence C    OpenFace: rows below it are invalid frames (default 0.8)
//   --face ID             OpenFace: the face_id to read (default: the first row's)
void add_source_flags(CLI::App* cmd, retarget::ReadOptions& read);

}  // namespace cli
