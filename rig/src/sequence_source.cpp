#include "rig/sequence_source.h"

#include "rig/builtin_performance.h"
#include "rig/error.h"
#include "sequence/handedness.h"

namespace rig {
namespace {

const char kBuiltinPrefix[] = "builtin:";
const char kBuiltinPerformance[] = "builtin:performance";

}  // namespace

bool is_builtin_sequence(const std::string& spec) { return spec == kBuiltinPerformance; }

retarget::Sequence load_sequence(const std::string& spec, const retarget::ReadOptions& options) {
  if (is_builtin_sequence(spec)) {
    retarget::Sequence performance = builtin_performance();
    retarget::apply_handedness(performance, options.mirror, options.swap, spec);
    return performance;
  }
  if (spec.rfind(kBuiltinPrefix, 0) == 0) {
    throw InputError(spec, 0, 0,
                     "not a built-in sequence, expected builtin:performance (or a file)");
  }
  return retarget::read_sequence(spec, options);
}

}  // namespace rig
