#include "method_flags.h"

#include <cstdio>

#include "retarget/method.h"

namespace cli {

void add_method_flags(CLI::App* cmd, std::vector<std::pair<std::string, std::string>>& given) {
  const retarget::MethodOptions defaults;
  auto number = [](double v) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%g", v);
    return std::string(buffer);
  };
  const std::pair<const char*, std::pair<std::string, const char*>> flags[] = {
      {"neighbors", {std::to_string(defaults.neighbors), "k of the neighbour graph"}},
      {"alpha", {number(defaults.alpha), "Weight of |w|^2 (> 0)"}},
      {"beta", {number(defaults.beta), "Weight of the graph term (times labels / frames)"}},
      {"gamma", {"scale", "rbf/poly gamma, or \"scale\" = 1 / (D var(X))"}},
      {"degree", {std::to_string(defaults.degree), "poly degree"}},
      {"coef0", {number(defaults.coef0), "poly coef0"}},
      {"C", {number(defaults.C), "svr box constraint"}},
      {"epsilon", {number(defaults.epsilon), "svr tube width"}},
      {"tol", {number(defaults.tol), "svr stopping tolerance on the KKT gap"}},
      {"landmarks", {std::to_string(defaults.landmarks), "Nystroem landmarks for rbf/poly"}}};
  for (const auto& [key, shown] : flags) {
    const std::string name = key;
    cmd->add_option_function<std::string>(
           "--" + name, [&given, name](const std::string& text) { given.emplace_back(name, text); },
           shown.second)
        ->default_str(shown.first);
  }
}

}  // namespace cli
