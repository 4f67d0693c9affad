#pragma once
// rig/ raises rigmap's one error hierarchy (<rigmap/error.h>); the names are brought into this
// namespace so that code in it says InputError.
#include "rigmap/error.h"

namespace rig {
using rigmap::InputError;
using rigmap::StageError;
}  // namespace rig
