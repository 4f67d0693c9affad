#pragma once
// The one way a command takes a sequence (a performance, an examples or a truth track): a file
// in any format retarget::read_sequence() reads, or a built-in take named "builtin:NAME".
//
//   "builtin:performance"   rig::builtin_performance() (8 s at 30 fps of ARKit coefficients,
//                           rig/builtin_performance.h); ReadOptions do not apply to it
//   anything else           retarget::read_sequence(spec, options)
//
// It lives in rig/ because the built-in take is written for the built-in faces.

#include <string>

#include "sequence/sequence.h"
#include "sequence/sequence_io.h"

namespace rig {

// True for a "builtin:" spec of a sequence that load_sequence() knows.
bool is_builtin_sequence(const std::string& spec);

// Throws InputError naming the spec for an unknown "builtin:" name, and whatever
// retarget::read_sequence() throws for a file.
retarget::Sequence load_sequence(const std::string& spec,
                                 const retarget::ReadOptions& options = {});

}  // namespace rig
