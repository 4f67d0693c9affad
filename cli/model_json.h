#pragma once
// Saving and loading a fitted retarget::Model as JSON (retarget/ stays Eigen-only, so this lives
// in cli/). The file:
//   { "format": "rigmap-model", "version": 1,
//     "method": "rls-lle-rbf",
//     "options": { "solver", "regularizer", "kernel", "neighbors", "alpha", "beta", "gamma",
//                  "degree", "coef0", "C", "epsilon", "tol", "landmarks", "lle_reg" },
//     "input_channels": [...D names], "output_channels": [...n names],
//     "input_mean": [D], "input_std": [D],
//     "landmarks": [[D] x m]  (kernel methods; [] for linear),
//     "weights": [[n] x m or D], "bias": [n],
//     "fit_frames", "num_labels", "feature_rank", "svr_converged",
//     "selection": {...}  (optional: what --select loo chose) }
// Numbers are written with 17 significant digits, so save -> load gives the same doubles.

#include <nlohmann/json.hpp>
#include <string>

#include "retarget/model.h"

namespace cli {

nlohmann::json model_to_json(const retarget::Model& model);
// Throws rig-free retarget::InputError(file, 0, 0, "key 'x': found ..., expected ...") on a
// missing or malformed key.
retarget::Model model_from_json(const nlohmann::json& j, const std::string& file);

// Written under a temporary name and renamed when complete. `extra` (an object, may be null) is
// merged in at the top level.
void save_model(const retarget::Model& model, const std::string& path,
                const nlohmann::json& extra = nullptr);
// Throws retarget::InputError naming the file (and the JSON key, or line and column of a syntax
// error) on a bad model file.
retarget::Model load_model(const std::string& path);

}  // namespace cli
