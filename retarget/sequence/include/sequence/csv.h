#pragma once
// Generic CSV sequences: the format of performances from any tracker, of rig-parameter tracks and
// of example (label) files.
//
//   frame,jawOpen,mouthSmile_L      <- header row, required: channel names, unique, non-empty
//   0,0.25,0.125                    <- optional first column `frame`: 0-based integer frame
//   3,0.5,-1e-3                        indices, strictly increasing (gaps allowed)
//
// Every other cell is a finite decimal number (no NaN, no infinity, no empty cell). Without a
// `frame` column the rows are frames 0, 1, 2, ... A column named `valid` (0 or 1), anywhere after
// `frame`, is read as the validity mask rather than as a channel: rigmap writes it when frames
// marked invalid (tracking lost) are kept, so that the mark survives a round trip. Blank lines
// are skipped; cells may be padded with spaces or wrapped in double quotes. The frame rate is not
// in the file: ReadOptions::fps, or 30. Values are written with the shortest text that reads back
// to the same double (std::to_chars), so write -> read is exact.

#include <iosfwd>
#include <string>

#include "sequence/sequence.h"
#include "sequence/sequence_io.h"

namespace retarget {

// Parses CSV text; `file` names it in errors. Throws InputError(file, line, column, ...).
Sequence parse_csv(const std::string& text, const std::string& file,
                   const ReadOptions& options = {});
Sequence read_csv(const std::string& path, const ReadOptions& options = {});

// Writes `sequence` as generic CSV (a `frame` column, the channels, and a `valid` column when any
// frame is marked invalid). Every value must be finite (asserted by write_sequence's checks).
void write_csv(const Sequence& sequence, std::ostream& out);

}  // namespace retarget
