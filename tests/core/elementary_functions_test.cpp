// Every function of escape/core/elementary_functions.hpp in every scalar the library evaluates
// models with: the value against double's, the first derivatives against central differences
// of the double function, the second derivatives (nested duals, Jet) against central
// differences of the first, the Jet's gradient against the dual numbers' bit for bit, the
// recorded tape re-evaluated near its recording point, and Structural's constants.

#include "escape/core/elementary_functions.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "escape/core/autodiff.hpp"
#include "escape/core/jet.hpp"
#include "escape/core/structural.hpp"
#include "escape/core/vector_field_tape.hpp"

namespace escape {
namespace {

using autodiff::Dual2Of;
using autodiff::DualOf;
using autodiff::JetOf;
using autodiff::Structural;
using autodiff::TapeDual;
using autodiff::TapeVar;

// f(x, y) as a template in the scalar, called unqualified as a model calls it; unary
// functions ignore y.
#define ESCAPE_FUNCTION(expression)                                                              \
  [](const auto& x, const auto& y) -> std::decay_t<decltype(x)> {                                \
    using std::abs, std::acos, std::asin, std::atan, std::atan2, std::cbrt, std::cos, std::cosh, \
        std::exp, std::hypot, std::log, std::pow, std::sin, std::sinh, std::sqrt, std::tan,      \
        std::tanh;                                                                               \
    static_cast<void>(x);                                                                        \
    static_cast<void>(y);                                                                        \
    return expression;                                                                           \
  }

// One function at one point (x, y), with the same expression in every scalar.
template <class F>
struct Case {
  std::string name;
  double x, y;
  F f;
  bool smooth = true;  // false at a kink (abs at 0): the tape holds at the point only
};

template <class F>
Case<F> make_case(std::string name, double x, double y, F f, bool smooth = true) {
  return {std::move(name), x, y, f, smooth};
}

// The checks of one case in every scalar.
template <class F>
void check(const Case<F>& c) {
  SCOPED_TRACE(c.name + " at (" + std::to_string(c.x) + ", " + std::to_string(c.y) + ")");
  const auto f = c.f;
  const double value = f(c.x, c.y);
  ASSERT_TRUE(std::isfinite(value));
  const double scale = std::max(1.0, std::abs(value));

  // First derivatives by central differences of the double function.
  const double h = 1e-6;
  const double fx = (f(c.x + h, c.y) - f(c.x - h, c.y)) / (2 * h);
  const double fy = (f(c.x, c.y + h) - f(c.x, c.y - h)) / (2 * h);
  // Central differences are O(h^2) accurate for smooth functions, O(h) at a kink.
  const double tolerance1 = c.smooth ? 1e-7 * std::max(1.0, std::abs(fx) + std::abs(fy)) : 10 * h;

  // The dual numbers, x and y the variables 0 and 1.
  using D = DualOf<2>;
  const D dx(c.x, 2, 0), dy(c.y, 2, 1);
  const D d = f(dx, dy);
  EXPECT_DOUBLE_EQ(d.value(), value);
  EXPECT_NEAR(d.derivatives()[0], fx, tolerance1);
  EXPECT_NEAR(d.derivatives()[1], fy, tolerance1);

  // Second derivatives: central differences of the duals' first derivatives.
  const auto gradient = [&](double x, double y) {
    const D r = f(D(x, 2, 0), D(y, 2, 1));
    return Eigen::Vector2d(r.derivatives());
  };
  Eigen::Matrix2d second;
  second.col(0) = (gradient(c.x + h, c.y) - gradient(c.x - h, c.y)) / (2 * h);
  second.col(1) = (gradient(c.x, c.y + h) - gradient(c.x, c.y - h)) / (2 * h);
  const double tolerance2 = 1e-6 * std::max(1.0, second.cwiseAbs().maxCoeff());

  // Nested duals.
  const Eigen::Vector2d z(c.x, c.y);
  const auto z2 = autodiff::seed2<2>(z);
  const Dual2Of<2> d2 = f(z2[0], z2[1]);
  EXPECT_DOUBLE_EQ(d2.value().value(), value);
  for (int i = 0; i < 2; ++i) {
    EXPECT_DOUBLE_EQ(d2.value().derivatives()[i], d.derivatives()[i]);
    for (int j = 0; j < 2; ++j) {
      if (c.smooth) {
        EXPECT_NEAR(d2.derivatives()[i].derivatives()[j], second(i, j), tolerance2) << i << j;
      }
    }
  }

  // The Jet: the duals' gradient bit for bit, the Hessian to round-off.
  const auto zj = autodiff::seed_jet<2>(z);
  const JetOf<2> j = f(zj[0], zj[1]);
  EXPECT_EQ(j.value(), d.value());
  EXPECT_EQ(j.gradient()[0], d.derivatives()[0]);
  EXPECT_EQ(j.gradient()[1], d.derivatives()[1]);
  for (int a = 0; a < 2; ++a) {
    for (int b = 0; b < 2; ++b) {
      if (c.smooth) {
        EXPECT_NEAR(j.hessian(a, b), second(a, b), tolerance2) << a << b;
      }
      EXPECT_NEAR(j.hessian(a, b), d2.derivatives()[a].derivatives()[b],
                  1e-12 * std::max(1.0, second.cwiseAbs().maxCoeff()))
          << a << b;
    }
  }

  // Structural: constants fold to double's value, an unknown argument stays unknown.
  EXPECT_DOUBLE_EQ(f(Structural(c.x), Structural(c.y)).value(), value);
  EXPECT_TRUE(f(Structural(c.x), Structural(c.y)).is_constant());
  EXPECT_FALSE(f(Structural::unknown(), Structural::unknown()).is_constant());

  // The tape: H = px f(x, y) records f (through TapeDual's values) as the output dx/dt and
  // its partials as -dpx/dt, -dpy/dt; Q = (f(x, y), 0) records f through TapeVar.
  const State at(c.x, c.y, 1.0, 0.0);
  const auto hamiltonian = [&](const StateT<TapeDual>& s) { return s[2] * f(s[0], s[1]); };
  const auto force = [&](const StateT<TapeVar>& s) {
    return Vector2T<TapeVar>(f(s[0], s[1]), TapeVar(0.0));
  };
  const autodiff::VectorFieldTape tape =
      autodiff::record_vector_field(at, hamiltonian, force, true);
  // Re-evaluated near the recording point (same branches), against the double function.
  for (const State& dz : {State(0, 0, 0, 0), State(1e-3, -2e-3, 0, 0), State(-2e-3, 1e-3, 0, 0)}) {
    if (!c.smooth && !dz.isZero()) continue;
    const State s = at + dz;
    std::array<double, 4> out{};
    std::vector<double> node(tape.nodes.size());
    for (std::size_t k = 0; k < tape.nodes.size(); ++k) {
      const autodiff::TapeNode& n = tape.nodes[k];
      const double a = n.a >= 0 && n.op != autodiff::TapeOp::kInput ? node[n.a] : 0.0;
      const double b = n.b >= 0 ? node[n.b] : 0.0;
      using autodiff::TapeOp;
      switch (n.op) {
        case TapeOp::kInput:
          node[k] = s[n.a];
          break;
        case TapeOp::kConstant:
          node[k] = n.constant;
          break;
        case TapeOp::kAdd:
          node[k] = a + b;
          break;
        case TapeOp::kSub:
          node[k] = a - b;
          break;
        case TapeOp::kMul:
          node[k] = a * b;
          break;
        case TapeOp::kDiv:
          node[k] = a / b;
          break;
        case TapeOp::kScale:
          node[k] = n.constant * a;
          break;
        case TapeOp::kShift:
          node[k] = a + n.constant;
          break;
        case TapeOp::kNeg:
          node[k] = -a;
          break;
        case TapeOp::kSqrt:
          node[k] = std::sqrt(a);
          break;
        case TapeOp::kExp:
          node[k] = std::exp(a);
          break;
        case TapeOp::kLog:
          node[k] = std::log(a);
          break;
        case TapeOp::kSin:
          node[k] = std::sin(a);
          break;
        case TapeOp::kCos:
          node[k] = std::cos(a);
          break;
        case TapeOp::kPow:
          node[k] = std::pow(a, n.constant);
          break;
        case TapeOp::kAntiderivative:
          node[k] = n.function(a);
          break;
      }
      if (dz.isZero()) {
        EXPECT_NEAR(node[k], n.value, 1e-14 * std::max(1.0, std::abs(n.value))) << "node " << k;
      }
    }
    for (int i = 0; i < 4; ++i) {
      const autodiff::TapeTerm& t = tape.outputs[static_cast<std::size_t>(i)];
      out[static_cast<std::size_t>(i)] = t.node < 0 ? t.constant : node[t.node];
    }
    const double fs = f(s[0], s[1]);
    const D ds = f(D(s[0], 2, 0), D(s[1], 2, 1));
    EXPECT_NEAR(out[0], fs, 1e-13 * scale) << dz.transpose();
    EXPECT_NEAR(out[2], -ds.derivatives()[0] + fs, tolerance1 * 1e-5) << dz.transpose();
    EXPECT_NEAR(out[3], -ds.derivatives()[1], tolerance1 * 1e-5) << dz.transpose();
  }
}

TEST(ElementaryFunctions, EveryFunctionInEveryScalar) {
  check(make_case("sqrt", 0.7, 0.0, ESCAPE_FUNCTION(sqrt(x))));
  check(make_case("cbrt", 0.7, 0.0, ESCAPE_FUNCTION(cbrt(x))));
  check(make_case("cbrt", -0.7, 0.0, ESCAPE_FUNCTION(cbrt(x))));
  check(make_case("exp", 0.7, 0.0, ESCAPE_FUNCTION(exp(x))));
  check(make_case("log", 0.7, 0.0, ESCAPE_FUNCTION(log(x))));
  check(make_case("pow 2.5", 0.7, 0.0, ESCAPE_FUNCTION(pow(x, 2.5))));
  check(make_case("pow -1.5", 0.7, 0.0, ESCAPE_FUNCTION(pow(x, -1.5))));
  for (const double at : {-0.7, 0.0, 0.7}) {
    check(make_case("pow 3", at, 0.0, ESCAPE_FUNCTION(pow(x, 3))));
    check(make_case("pow 4.0", at, 0.0, ESCAPE_FUNCTION(pow(x, 4.0))));
    check(make_case("pow 2", at, 0.0, ESCAPE_FUNCTION(pow(x, 2))));
    check(make_case("pow 1", at, 0.0, ESCAPE_FUNCTION(pow(x, 1))));
    check(make_case("pow 1.0", at, 0.0, ESCAPE_FUNCTION(pow(x, 1.0))));
    check(make_case("pow 0", at, 0.0, ESCAPE_FUNCTION(pow(x, 0) + x)));
    check(make_case("abs", at, 0.0, ESCAPE_FUNCTION(abs(x)), at != 0.0));
    check(make_case("x abs x", at, 0.0, ESCAPE_FUNCTION(x * abs(x)), at != 0.0));
  }
  check(make_case("pow -2", -0.7, 0.0, ESCAPE_FUNCTION(pow(x, -2))));
  check(make_case("sin", 0.7, 0.0, ESCAPE_FUNCTION(sin(x))));
  check(make_case("cos", 0.7, 0.0, ESCAPE_FUNCTION(cos(x))));
  check(make_case("tan", 0.7, 0.0, ESCAPE_FUNCTION(tan(x))));
  check(make_case("asin", 0.3, 0.0, ESCAPE_FUNCTION(asin(x))));
  check(make_case("acos", 0.3, 0.0, ESCAPE_FUNCTION(acos(x))));
  check(make_case("atan", 0.7, 0.0, ESCAPE_FUNCTION(atan(x))));
  check(make_case("atan", -2.5, 0.0, ESCAPE_FUNCTION(atan(x))));
  check(make_case("sinh", 0.7, 0.0, ESCAPE_FUNCTION(sinh(x))));
  check(make_case("cosh", -0.7, 0.0, ESCAPE_FUNCTION(cosh(x))));
  for (const double at : {-0.7, 0.0, 0.7, 3.0}) {
    check(make_case("tanh", at, 0.0, ESCAPE_FUNCTION(tanh(x))));
  }
  // atan2 in each quadrant and on both sides of the ratio's switch (|y| < |x|, |y| > |x|).
  for (const auto& [u, v] : std::vector<std::pair<double, double>>{
           {0.7, 0.3}, {0.3, 0.7}, {-0.7, 0.3}, {-0.3, 0.7}, {-0.7, -0.3}, {0.3, -0.7}}) {
    check(make_case("atan2", u, v, ESCAPE_FUNCTION(atan2(y, x))));
    check(make_case("hypot", u, v, ESCAPE_FUNCTION(hypot(x, y))));
  }
  check(make_case("atan2 of a double", 0.7, 0.0, ESCAPE_FUNCTION(atan2(x, 0.4) + atan2(0.4, x))));
  check(make_case("hypot of a double", 0.7, 0.0, ESCAPE_FUNCTION(hypot(x, 0.4) + hypot(0.4, x))));
  // Compositions of expressions (Eigen's dual expression templates as arguments).
  check(make_case("composed", 0.7, 0.3,
                  ESCAPE_FUNCTION(abs(x - 1.0) * atan(2.0 * y) + pow(x * y, 3) +
                                  hypot(x - y, 2.0 * x) + cbrt(x + y) * tanh(x * y))));
}

// Where a function is not differentiable, the derivatives are as documented: abs at 0 has
// derivative 0, sqrt at 0 an infinite one, atan2 and hypot at (0, 0) NaN.
TEST(ElementaryFunctions, NonDifferentiablePointsAreAsDocumented) {
  using D = DualOf<1>;
  using std::abs, std::atan2, std::hypot, std::sqrt;
  EXPECT_EQ(abs(D(0.0, 1, 0)).derivatives()[0], 0.0);
  EXPECT_EQ(abs(autodiff::JetOf<1>::variable(0.0, 0)).gradient()[0], 0.0);
  EXPECT_TRUE(std::isinf(sqrt(D(0.0, 1, 0)).derivatives()[0]));
  EXPECT_TRUE(std::isinf(sqrt(autodiff::JetOf<1>::variable(0.0, 0)).gradient()[0]));
  EXPECT_TRUE(std::isnan(hypot(D(0.0, 1, 0), D(0.0, 1, 0)).derivatives()[0]));
  EXPECT_TRUE(std::isnan(atan2(D(0.0, 1, 0), D(0.0, 1, 0)).derivatives()[0]));
  const auto j = autodiff::JetOf<1>::variable(0.0, 0);
  EXPECT_TRUE(std::isnan(hypot(j, j).gradient()[0]));
  EXPECT_TRUE(std::isnan(atan2(j, j).gradient()[0]));
}

// Integer powers are recorded as products: exact at 0, where the recurrence of kPow would
// divide by the base.
TEST(ElementaryFunctions, TheTapeRecordsIntegerPowersAsProducts) {
  const auto hamiltonian = [](const StateT<TapeDual>& s) {
    using std::pow;
    return 0.5 * s[2] * s[2] + pow(s[0], 4) + pow(s[1], 3.0);
  };
  const auto none = [](const StateT<TapeVar>&) {
    return Vector2T<TapeVar>(TapeVar(0.0), TapeVar(0.0));
  };
  const autodiff::VectorFieldTape tape =
      autodiff::record_vector_field(State::Zero(), hamiltonian, none, false);
  for (const autodiff::TapeNode& n : tape.nodes) EXPECT_NE(n.op, autodiff::TapeOp::kPow);
}

}  // namespace
}  // namespace escape
