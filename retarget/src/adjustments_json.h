#pragma once
// Private to the retarget library: the JSON form of adjustments (retarget/adjustments.h), for
// --adjustments files, job keys and the model file.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "retarget/adjustments.h"

namespace retarget::detail {

// What adjustments_from_json throws: the path of the bad key (object keys, and array indices as
// "[2]") and what is wrong there ("expected a number, found \"x\"").
struct AdjustmentKeyError {
  std::vector<std::string> steps;
  std::string message;
};

// An object of output name -> {gain, offset, min, max, curve}; the entries' `where` left empty.
AdjustmentSpec adjustments_from_json(const nlohmann::json& j);

// "mouth_open.curve[2]" for the steps {"mouth_open", "curve", "[2]"} (after `prefix`, a dot
// between them when both are there).
std::string adjustment_key_path(const std::string& prefix, const std::vector<std::string>& steps);

// The object of the outputs whose adjustment is not the identity, each with the keys that differ
// from the identity; `names`: one per adjustment.
nlohmann::json adjustments_to_json(const std::vector<OutputAdjustment>& adjustments,
                                   const std::vector<std::string>& names);

}  // namespace retarget::detail
