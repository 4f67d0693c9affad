#pragma once
// The contract methods' hyperparameter flags (--neighbors, --alpha, ... --landmarks) of
// `retarget`: kept as typed, in order, for retarget's one option parser
// (retarget/method_options.h), which also reads a job's options and Python's keywords. The
// defaults in the help are MethodOptions'.

#include <CLI/CLI.hpp>
#include <string>
#include <utility>
#include <vector>

namespace cli {

// Each flag given appends (key, text) to `given` (which must outlive parsing).
void add_method_flags(CLI::App* cmd, std::vector<std::pair<std::string, std::string>>& given);

}  // namespace cli
