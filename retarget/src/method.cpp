#include "retarget/method.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "sequence/error.h"

namespace retarget {

std::string solver_name(Solver solver) { return solver == Solver::kRls ? "rls" : "svr"; }

std::string regularizer_name(Regularizer reg) {
  switch (reg) {
    case Regularizer::kNone:
      return "none";
    case Regularizer::kLaplacian:
      return "laplacian";
    case Regularizer::kLle:
      return "lle";
  }
  return "?";
}

Solver parse_solver(const std::string& name) {
  if (name == "rls") return Solver::kRls;
  if (name == "svr") return Solver::kSvr;
  throw InputError("--solver", 0, 0, "unknown solver '" + name + "', expected rls or svr");
}

Regularizer parse_regularizer(const std::string& name) {
  if (name == "none") return Regularizer::kNone;
  if (name == "laplacian") return Regularizer::kLaplacian;
  if (name == "lle") return Regularizer::kLle;
  throw InputError("--regularizer", 0, 0,
                   "unknown regularizer '" + name + "', expected none, laplacian or lle");
}

std::string method_name(const MethodOptions& o) {
  return solver_name(o.solver) + "-" + regularizer_name(o.regularizer) + "-" +
         kernel_name(o.kernel);
}

MethodOptions parse_method(const std::string& name, MethodOptions base) {
  const auto a = name.find('-');
  const auto b = a == std::string::npos ? a : name.find('-', a + 1);
  if (b == std::string::npos) {
    throw InputError("method", 0, 0,
                     "'" + name +
                         "' is not a method name, expected <solver>-<regularizer>-<kernel>"
                         " such as rls-lle-rbf");
  }
  base.solver = parse_solver(name.substr(0, a));
  base.regularizer = parse_regularizer(name.substr(a + 1, b - a - 1));
  base.kernel = parse_kernel(name.substr(b + 1));
  return base;
}

std::vector<std::string> method_names() {
  std::vector<std::string> names;
  for (const char* s : {"rls", "svr"}) {
    for (const char* r : {"none", "laplacian", "lle"}) {
      for (const char* k : {"linear", "rbf", "poly"}) {
        names.push_back(std::string(s) + "-" + r + "-" + k);
      }
    }
  }
  return names;
}

namespace {
void require(bool ok, const char* option, double value, const char* expected) {
  if (ok) return;
  std::ostringstream s;
  s << "found " << value << ", expected " << expected;
  throw InputError(option, 0, 0, s.str());
}
}  // namespace

void check_method_options(const MethodOptions& o) {
  require(std::isfinite(o.alpha) && o.alpha > 0, "--alpha", o.alpha, "a number > 0");
  require(std::isfinite(o.beta) && o.beta >= 0, "--beta", o.beta, "a number >= 0");
  require(std::isfinite(o.gamma) && o.gamma >= 0, "--gamma", o.gamma,
          "a number > 0 (or 0 for \"scale\")");
  require(o.neighbors >= 1, "--neighbors", o.neighbors, "an integer >= 1");
  require(o.degree >= 1, "--degree", o.degree, "an integer >= 1");
  require(std::isfinite(o.coef0), "--coef0", o.coef0, "a finite number");
  require(std::isfinite(o.C) && o.C > 0, "--C", o.C, "a number > 0");
  require(std::isfinite(o.epsilon) && o.epsilon >= 0, "--epsilon", o.epsilon, "a number >= 0");
  require(std::isfinite(o.tol) && o.tol > 0, "--tol", o.tol, "a number > 0");
  require(o.landmarks >= 1, "--landmarks", o.landmarks, "an integer >= 1");
  require(std::isfinite(o.lle_reg) && o.lle_reg >= 0, "lle_reg", o.lle_reg, "a number >= 0");
}

std::string describe_method_options(const MethodOptions& o) {
  char buf[512];
  std::string s = method_name(o);
  if (o.kernel != KernelType::kLinear) {
    std::snprintf(buf, sizeof buf, " gamma=%.6g", o.gamma);
    s += buf;
    if (o.kernel == KernelType::kPoly) {
      std::snprintf(buf, sizeof buf, " degree=%d coef0=%g", o.degree, o.coef0);
      s += buf;
    }
  }
  std::snprintf(buf, sizeof buf, " alpha=%.6g", o.alpha);
  s += buf;
  if (o.regularizer != Regularizer::kNone) {
    std::snprintf(buf, sizeof buf, " beta=%.6g neighbors=%d", o.beta, o.neighbors);
    s += buf;
  }
  if (o.solver == Solver::kSvr) {
    std::snprintf(buf, sizeof buf, " C=%.6g epsilon=%.6g tol=%g", o.C, o.epsilon, o.tol);
    s += buf;
  }
  return s;
}

double parse_gamma(const std::string& text) {
  if (text == "scale") return 0.0;
  try {
    size_t used = 0;
    const double gamma = std::stod(text, &used);
    if (used == text.size() && gamma > 0 && std::isfinite(gamma)) return gamma;
  } catch (const std::exception&) {
  }
  throw InputError("--gamma", 0, 0, "found '" + text + "', expected a number > 0 or \"scale\"");
}

}  // namespace retarget
