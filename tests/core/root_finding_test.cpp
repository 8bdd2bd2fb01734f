#include "escape/core/root_finding.hpp"

#include <gtest/gtest.h>

#include <boost/math/tools/toms748_solve.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "test_support.hpp"

namespace escape {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

using testing::message_of;

TEST(RootFinding, FindsKnownRootsToTheTolerance) {
  struct Case {
    std::string name;
    std::function<double(double)> f;
    double a, b, root;
  };
  const std::vector<Case> cases = {
      {"x^2 - 2", [](double x) { return x * x - 2.0; }, 1.0, 2.0, std::sqrt(2.0)},
      {"cos x - x", [](double x) { return std::cos(x) - x; }, 0.0, 1.0, 0.7390851332151607},
      {"Wallis' cubic, reversed bracket", [](double x) { return (x * x - 2.0) * x - 5.0; }, 3.0,
       2.0, 2.0945514815423265},
      {"tan x - x", [](double x) { return std::tan(x) - x; }, 4.0, 4.6, 4.493409457909064},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const RootSummary s = find_root(c.f, c.a, c.b);
    ASSERT_EQ(s.stop, RootStop::kConverged) << to_string(s.stop);
    EXPECT_TRUE(s.converged());
    EXPECT_NEAR(s.root, c.root, 8.0 * kEps * std::abs(c.root));
    EXPECT_LE(s.bracket.lower, s.bracket.upper);
    EXPECT_LE(s.bracket.lower, c.root + 4.0 * kEps * std::abs(c.root));
    EXPECT_GE(s.bracket.upper, c.root - 4.0 * kEps * std::abs(c.root));
    EXPECT_EQ(s.f_root, c.f(s.root));
    EXPECT_EQ(s.bracket.f_lower, c.f(s.bracket.lower));
    EXPECT_EQ(s.bracket.f_upper, c.f(s.bracket.upper));
    EXPECT_TRUE(s.root == s.bracket.lower || s.root == s.bracket.upper);
    EXPECT_GT(s.iterations, 0);
    EXPECT_EQ(s.evaluations, s.iterations + 2);
  }
}

// The steps are Boost's: the final bracket is the one toms748_solve returns.
TEST(RootFinding, GivesTheBracketOfBoostsToms748) {
  auto f = [](double x) { return std::exp(x) - 3.0 * x * x; };
  std::uintmax_t iterations = 100;
  const auto boost_bracket = boost::math::tools::toms748_solve(
      f, -1.0, 0.5, boost::math::tools::eps_tolerance<double>(52), iterations);
  const RootSummary s = find_root(f, -1.0, 0.5);
  EXPECT_EQ(s.bracket.lower, boost_bracket.first);
  EXPECT_EQ(s.bracket.upper, boost_bracket.second);
  EXPECT_EQ(static_cast<std::uintmax_t>(s.evaluations), iterations);  // Boost counts the ends

  // An exact root inside (the first secant step lands on it): the bracket collapses.
  auto linear = [](double x) { return x - 0.5; };
  iterations = 100;
  const auto boost_exact = boost::math::tools::toms748_solve(
      linear, 0.0, 1.0, boost::math::tools::eps_tolerance<double>(52), iterations);
  const RootSummary exact = find_root(linear, 0.0, 1.0);
  EXPECT_EQ(exact.stop, RootStop::kConverged);
  EXPECT_EQ(exact.bracket.lower, boost_exact.first);
  EXPECT_EQ(exact.bracket.upper, boost_exact.second);
  EXPECT_EQ(exact.bracket.width(), 0.0);
  EXPECT_EQ(exact.root, 0.5);
  EXPECT_EQ(exact.f_root, 0.0);
}

TEST(RootFinding, AnEndThatIsARootNeedsNoIteration) {
  int calls = 0;
  auto f = [&](double x) {
    ++calls;
    return x - 1.0;
  };
  const RootSummary given = find_root(f, 1.0, 3.0, 0.0, 2.0);
  EXPECT_EQ(given.stop, RootStop::kConverged);
  EXPECT_EQ(given.root, 1.0);
  EXPECT_EQ(given.f_root, 0.0);
  EXPECT_EQ(given.bracket.lower, 1.0);
  EXPECT_EQ(given.bracket.upper, 1.0);
  EXPECT_EQ(given.iterations, 0);
  EXPECT_EQ(given.evaluations, 0);
  EXPECT_EQ(calls, 0);
  const RootSummary evaluated = find_root(f, -2.0, 1.0);
  EXPECT_EQ(evaluated.stop, RootStop::kConverged);
  EXPECT_EQ(evaluated.root, 1.0);
  EXPECT_EQ(evaluated.evaluations, 2);
}

TEST(RootFinding, StopsAtTheToleranceInXOrF) {
  auto f = [](double x) { return std::cos(x) - x; };
  const RootSummary tight = find_root(f, 0.0, 1.0);
  RootOptions coarse;
  coarse.absolute_tolerance = 1e-4;
  coarse.relative_tolerance = 0.0;
  const RootSummary in_x = find_root(f, 0.0, 1.0, coarse);
  EXPECT_EQ(in_x.stop, RootStop::kConverged);
  EXPECT_LE(in_x.bracket.width(), 1e-4);
  EXPECT_LT(in_x.iterations, tight.iterations);

  RootOptions in_f;
  in_f.relative_tolerance = 0.0;
  in_f.function_tolerance = 1e-3;
  const RootSummary by_f = find_root(f, 0.0, 1.0, in_f);
  EXPECT_EQ(by_f.stop, RootStop::kConverged);
  EXPECT_LE(std::abs(by_f.f_root), 1e-3);
  EXPECT_LT(by_f.iterations, tight.iterations);
  // The bracket still holds the sign change.
  EXPECT_LE(by_f.bracket.f_lower * by_f.bracket.f_upper, 0.0);
}

TEST(RootFinding, BracketConvergedIsAFurtherStoppingTest) {
  auto f = [](double x) { return x * x * x - 2.0; };
  RootOptions options;
  options.relative_tolerance = 0.0;
  int calls = 0;
  options.bracket_converged = [&](const RootBracket& b) {
    ++calls;
    EXPECT_LE(b.f_lower * b.f_upper, 0.0);
    return b.width() < 0.1;
  };
  const RootSummary s = find_root(f, 0.0, 2.0, options);
  EXPECT_EQ(s.stop, RootStop::kConverged);
  EXPECT_LT(s.bracket.width(), 0.1);
  EXPECT_GT(calls, 0);
  EXPECT_LE(s.bracket.lower, std::cbrt(2.0));
  EXPECT_GE(s.bracket.upper, std::cbrt(2.0));
}

TEST(RootFinding, ReportsMaxIterations) {
  auto f = [](double x) { return x * x - 2.0; };
  RootOptions options;
  options.max_iterations = 2;
  const RootSummary s = find_root(f, 0.0, 10.0, options);
  EXPECT_EQ(s.stop, RootStop::kMaxIterations);
  EXPECT_FALSE(s.converged());
  EXPECT_EQ(s.iterations, 2);
  EXPECT_EQ(s.evaluations, 4);
  EXPECT_LT(s.bracket.lower, std::sqrt(2.0));
  EXPECT_GT(s.bracket.upper, std::sqrt(2.0));
}

TEST(RootFinding, ReportsEvaluatedEndsThatDoNotBracket) {
  const RootSummary s = find_root([](double x) { return x * x + 1.0; }, -1.0, 2.0);
  EXPECT_EQ(s.stop, RootStop::kNotBracketed);
  EXPECT_EQ(s.iterations, 0);
  EXPECT_EQ(s.evaluations, 2);
  EXPECT_EQ(s.bracket.lower, -1.0);
  EXPECT_EQ(s.bracket.upper, 2.0);
  EXPECT_EQ(s.root, -1.0);  // the smaller |f|
  EXPECT_EQ(s.f_root, 2.0);
}

TEST(RootFinding, ReportsANonFiniteValue) {
  // At an end it evaluates.
  const RootSummary end = find_root([](double x) { return std::log(x); }, -1.0, 2.0);
  EXPECT_EQ(end.stop, RootStop::kNonFiniteValue);
  EXPECT_EQ(end.root, 2.0);  // the finite end
  // Inside the bracket (the first secant step lands at 0.1): the last bracket is kept.
  auto hole = [](double x) { return x > 0.0 && x < 0.5 ? std::nan("") : x - 0.1; };
  const RootSummary inside = find_root(hole, -1.0, 1.0);
  EXPECT_EQ(inside.stop, RootStop::kNonFiniteValue);
  EXPECT_EQ(inside.iterations, 1);
  EXPECT_EQ(inside.bracket.lower, -1.0);
  EXPECT_EQ(inside.bracket.upper, 1.0);
  EXPECT_EQ(inside.root, 1.0);
  EXPECT_EQ(inside.f_root, hole(1.0));
}

TEST(RootFinding, PassesTheFunctionsExceptionsThrough) {
  auto f = [](double x) -> double {
    if (x > 0.0 && x < 1.0) throw std::runtime_error("no value inside (0, 1)");
    return x - 0.5;
  };
  EXPECT_THROW(find_root(f, -1.0, 2.0), std::runtime_error);
}

TEST(RootFinding, RejectsBadInputNamingTheValues) {
  auto f = [](double x) { return x; };
  const std::string same_sign = message_of([&] { find_root(f, 1.0, 2.0, 3.0, 4.5); });
  EXPECT_NE(same_sign.find("[1, 2] does not bracket a root"), std::string::npos) << same_sign;
  EXPECT_NE(same_sign.find("f(1) = 3"), std::string::npos) << same_sign;
  EXPECT_NE(same_sign.find("f(2) = 4.5"), std::string::npos) << same_sign;

  const std::string nan_value = message_of([&] { find_root(f, 1.0, 2.0, -1.0, NAN); });
  EXPECT_NE(nan_value.find("f(2) = nan"), std::string::npos) << nan_value;

  const std::string infinite_end = message_of([&] { find_root(f, -INFINITY, 2.0); });
  EXPECT_NE(infinite_end.find("a = -inf"), std::string::npos) << infinite_end;
  const std::string empty = message_of([&] { find_root(f, 0.25, 0.25); });
  EXPECT_NE(empty.find("a = 0.25, b = 0.25"), std::string::npos) << empty;

  RootOptions options;
  options.absolute_tolerance = -1e-3;
  const std::string tolerance = message_of([&] { find_root(f, -1.0, 1.0, options); });
  EXPECT_NE(tolerance.find("absolute_tolerance must be finite and >= 0, got -0.001"),
            std::string::npos)
      << tolerance;
  options = RootOptions();
  options.max_iterations = 0;
  const std::string iterations = message_of([&] { find_root(f, -1.0, 1.0, options); });
  EXPECT_NE(iterations.find("max_iterations must be >= 1, got 0"), std::string::npos) << iterations;
}

// A relative tolerance below 4 eps cannot be met by a bracket of doubles (adjacent doubles are
// up to eps apart relative to them): refused up front, naming the smallest meaningful value,
// rather than run to max_iterations. 0 (no relative test) stays valid.
TEST(RootFinding, UnreachableRelativeToleranceIsRefused) {
  const auto f = [](double x) { return x * x - 2.0; };
  RootOptions options;
  options.relative_tolerance = 1e-300;
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("relative_tolerance 1e-300 cannot be met in double precision"),
            std::string::npos)
      << error;
  EXPECT_NE(error.find("at least 8.881784197001252e-16"), std::string::npos) << error;
  EXPECT_THROW(find_root(f, 1.0, 2.0, options), std::invalid_argument);
  options.relative_tolerance = 4.0 * std::numeric_limits<double>::epsilon();
  const RootSummary tight = find_root(f, 1.0, 2.0, options);
  EXPECT_TRUE(tight.converged()) << to_string(tight.stop);
  EXPECT_NEAR(tight.root, std::sqrt(2.0), 4e-16);
  options.relative_tolerance = 0.0;
  options.absolute_tolerance = 1e-12;
  EXPECT_TRUE(options.IsValid(&error)) << error;
}

TEST(RootFinding, IterationCountHasAnUpperBound) {
  RootOptions options;
  options.max_iterations = 100000;
  std::string error;
  EXPECT_TRUE(options.IsValid(&error)) << error;
  options.max_iterations = 2000000000;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("max_iterations must be at most 100000, got 2000000000"), std::string::npos)
      << error;
}

TEST(RootFinding, StopReasonsHaveNames) {
  EXPECT_EQ(to_string(RootStop::kConverged), "converged");
  EXPECT_EQ(to_string(RootStop::kMaxIterations), "max iterations");
  EXPECT_EQ(to_string(RootStop::kNotBracketed), "not bracketed");
  EXPECT_EQ(to_string(RootStop::kNonFiniteValue), "non-finite value");
}

}  // namespace
}  // namespace escape
