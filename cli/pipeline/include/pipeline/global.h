#pragma once
// What every part of the pipeline sees: the options a front door sets once (quiet, verbose, who
// hears the pipeline's lines and progress), the error types it throws, and the data root.

#include <stdexcept>
#include <string>

#include "base/error.h"

namespace pipeline {

class Reporter;

// Options every stage and command sees.
struct GlobalOptions {
  bool quiet = false;    // errors only
  bool verbose = false;  // extra detail (renderer string, timings per stage)
  // Who hears the lines and the progress (pipeline/report.h): the command line's terminal, a
  // Python caller; nullptr: no one (the pipeline itself never prints).
  Reporter* reporter = nullptr;
};

// Bad input found by the pipeline itself (an option that names nothing, a mismatch between
// files) and a stage that failed for another reason: rigmap's one error hierarchy
// (<base/error.h>).
using UsageError = rigmap::InputError;
using StageError = rigmap::StageError;
// A comparison that found a difference beyond its thresholds (the command line's exit 4).
struct DifferenceFound : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The data root for "data:" paths in rig descriptions: `given` (--data-root), else
// $RIGMAP_DATA_ROOT, else ../shared/data when it exists, else "".
std::string data_root_or_default(const std::string& given);

}  // namespace pipeline
