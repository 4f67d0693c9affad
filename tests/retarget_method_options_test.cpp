// The one parser of a method's options (retarget/method_options.h): the keys, their types and
// ranges, and what each refusal names.
#include <gtest/gtest.h>

#include <string>

#include "retarget/method_options.h"
#include "sequence/error.h"

using retarget::MethodOptionValue;

namespace {

std::string refusal(const std::string& method, const std::string& key,
                    const MethodOptionValue& value) {
  try {
    retarget::MethodSettings settings = retarget::method_settings(method);
    retarget::set_method_option(settings, key, value, "here." + key);
  } catch (const retarget::InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(MethodOptions, SetsEveryKeyFromEachDoorsKindOfValue) {
  retarget::MethodSettings s = retarget::method_settings("svr-lle-poly");
  EXPECT_EQ(s.spec.method, "svr-lle-poly");
  EXPECT_EQ(s.spec.options.solver, retarget::Solver::kSvr);
  retarget::set_method_option(s, "neighbors", MethodOptionValue::integer(7), "neighbors");
  retarget::set_method_option(s, "alpha", MethodOptionValue::number(0.25), "alpha");
  retarget::set_method_option(s, "beta", MethodOptionValue::integer(0), "beta");
  retarget::set_method_option(s, "gamma", MethodOptionValue::text("0.5"), "--gamma");
  retarget::set_method_option(s, "degree", MethodOptionValue::text("2"), "--degree");
  retarget::set_method_option(s, "coef0", MethodOptionValue::number(-1.5), "coef0");
  retarget::set_method_option(s, "C", MethodOptionValue::number(10), "C");
  retarget::set_method_option(s, "epsilon", MethodOptionValue::number(0.02), "epsilon");
  retarget::set_method_option(s, "tol", MethodOptionValue::number(1e-4), "tol");
  retarget::set_method_option(s, "landmarks", MethodOptionValue::integer(64), "landmarks");
  retarget::set_method_option(s, "select", MethodOptionValue::word("loo"), "select");
  retarget::set_method_option(s, "smooth", MethodOptionValue::number(0.1), "smooth");
  EXPECT_EQ(s.spec.options.neighbors, 7);
  EXPECT_EQ(s.spec.options.alpha, 0.25);
  EXPECT_EQ(s.spec.options.beta, 0.0);
  EXPECT_EQ(s.spec.options.gamma, 0.5);
  EXPECT_EQ(s.spec.options.degree, 2);
  EXPECT_EQ(s.spec.options.coef0, -1.5);
  EXPECT_EQ(s.spec.options.C, 10.0);
  EXPECT_EQ(s.spec.options.epsilon, 0.02);
  EXPECT_EQ(s.spec.options.tol, 1e-4);
  EXPECT_EQ(s.spec.options.landmarks, 64);
  EXPECT_TRUE(s.spec.select_loo);
  EXPECT_EQ(s.smooth_seconds, 0.1);
  retarget::set_method_option(s, "gamma", MethodOptionValue::word("scale"), "gamma");
  EXPECT_EQ(s.spec.options.gamma, 0.0);  // resolved at fit time
  retarget::set_method_option(s, "select", MethodOptionValue::word("none"), "select");
  EXPECT_FALSE(s.spec.select_loo);
  EXPECT_EQ(retarget::method_option_keys().size(), 12u);
}

TEST(MethodOptions, RefusesWithThePathWhatWasExpectedAndWhatWasFound) {
  EXPECT_EQ(
      refusal("auto", "alfa", MethodOptionValue::number(1)).rfind("here.alfa: unknown option", 0),
      0u);
  EXPECT_EQ(refusal("auto", "neighbors", MethodOptionValue::number(1.5)),
            "here.neighbors: expected an integer >= 1, found 1.5");
  EXPECT_EQ(refusal("auto", "neighbors", MethodOptionValue::integer(0)),
            "here.neighbors: expected an integer >= 1, found 0");
  EXPECT_EQ(refusal("auto", "neighbors", MethodOptionValue::text("2.0")),
            "here.neighbors: expected an integer >= 1, found '2.0'");
  EXPECT_EQ(refusal("auto", "alpha", MethodOptionValue::number(0)),
            "here.alpha: expected a number > 0, found 0");
  EXPECT_EQ(refusal("auto", "alpha", MethodOptionValue::word("0.5")),
            "here.alpha: expected a number, found \"0.5\"");  // a job's string is not a number
  EXPECT_EQ(refusal("auto", "alpha", MethodOptionValue::other("true")),
            "here.alpha: expected a number, found true");
  EXPECT_EQ(refusal("auto", "alpha", MethodOptionValue::text("1e999")),
            "here.alpha: expected a finite number, found '1e999'");
  EXPECT_EQ(refusal("auto", "gamma", MethodOptionValue::word("wide")),
            "here.gamma: expected a number > 0 or \"scale\", found \"wide\"");
  EXPECT_EQ(refusal("auto", "select", MethodOptionValue::word("kfold")),
            "here.select: expected \"loo\" or \"none\", found \"kfold\"");
  EXPECT_EQ(refusal("auto", "smooth", MethodOptionValue::number(-0.1)),
            "here.smooth: expected seconds >= 0, found -0.1");
  EXPECT_EQ(refusal("auto", "beta", MethodOptionValue::text("")),
            "here.beta: expected a number, found ''");
  EXPECT_THROW(retarget::method_settings("magic-none-rbf", "methods[1].name"),
               retarget::InputError);
  try {
    retarget::method_settings("magic-none-rbf", "methods[1].name");
  } catch (const retarget::InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("methods[1].name: 'magic-none-rbf' is not a method", 0),
              0u)
        << e.what();
  }
}
