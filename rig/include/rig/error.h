#pragma once
// rig/ raises rigmap's one error hierarchy (<base/error.h>); the names are brought into this
// namespace so that code in it says InputError.
#include "base/error.h"

namespace rig {
using rigmap::InputError;
using rigmap::StageError;
}  // namespace rig
