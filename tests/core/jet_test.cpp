#include "escape/core/jet.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "escape/core/autodiff.hpp"

namespace escape {
namespace {

// Value, gradient and Hessian of a Jet evaluation of f at z.
template <class F>
void jet_derivatives(F&& f, const State& z, double* value, State* gradient, Matrix4* hessian) {
  const autodiff::Jet y = f(autodiff::seed_jet(z));
  *value = y.value();
  for (int i = 0; i < kStateDimension; ++i) {
    (*gradient)[i] = y.gradient()[static_cast<std::size_t>(i)];
    for (int j = 0; j < kStateDimension; ++j) (*hessian)(i, j) = y.hessian(i, j);
  }
}

// Every operation and elementary function of Jet but pow and abs (which Eigen's nested
// duals lack),
// with constants on either side.
template <class T>
T everything(const StateT<T>& z) {
  using std::cos;
  using std::exp;
  using std::log;
  using std::sin;
  using std::sqrt;
  T a = z[0] * z[1] - z[2] / z[3] + 2.0 / (1.5 + z[0] * z[0]);
  a += sqrt(2.0 + z[1] * z[3]) - (1.0 - z[2]) * 0.5 + z[3] / 3.0 + 0.25 * z[1];
  a *= exp(0.3 * z[2]) + log(2.0 + z[0]) + sin(z[1] - z[3]) * cos(z[0] + z[2]);
  a -= T(-0.7) * (z[2] - 1.0);
  a /= 1.0 + z[1] * z[1];
  a += -z[0] + z[1] - 3.0 + 4.0 * (z[2] - z[3]);
  return a / 2.0 - z[0] * T(0.5);
}

TEST(Jet, GradientIsTheDualGradientBitForBitAndHessianAgreesWithNestedDuals) {
  for (const State& z : {State(0.3, -0.5, 0.7, 0.9), State(-0.8, 0.2, 1.6, -1.3)}) {
    const auto f = [](const auto& x) { return everything(x); };
    double value = 0.0;
    State gradient;
    Matrix4 hessian;
    jet_derivatives(f, z, &value, &gradient, &hessian);
    EXPECT_EQ(value, everything<double>(z));
    const State dual = autodiff::gradient(f, z);
    for (int i = 0; i < kStateDimension; ++i) EXPECT_EQ(gradient[i], dual[i]) << i;
    const Matrix4 nested = autodiff::hessian(f, z);
    EXPECT_LT((hessian - nested).cwiseAbs().maxCoeff(), 1e-14 * nested.cwiseAbs().maxCoeff())
        << hessian << "\n\n"
        << nested;
    EXPECT_EQ((hessian - hessian.transpose()).cwiseAbs().maxCoeff(), 0.0);
  }
}

TEST(Jet, SecondDerivativesMatchHandDerivatives) {
  // f = z0^2 z1 + sqrt(1 + z2^2) / (2 + z3^2) as in autodiff_test.cpp, and pow.
  {
    const autodiff::Jet x = +autodiff::Jet::variable(1.3, 1);
    const autodiff::Jet y = pow(x, 2.5);
    EXPECT_NEAR(y.value(), std::pow(1.3, 2.5), 1e-15);
    EXPECT_NEAR(y.gradient()[1], 2.5 * std::pow(1.3, 1.5), 1e-14);
    EXPECT_EQ(y.gradient()[0], 0.0);
    EXPECT_NEAR(y.hessian(1, 1), 3.75 * std::pow(1.3, 0.5), 1e-14);
    EXPECT_EQ(y.hessian(0, 1), 0.0);
    const autodiff::Jet a = abs(1.0 - x * x);
    EXPECT_NEAR(a.value(), 0.69, 1e-15);
    EXPECT_NEAR(a.gradient()[1], 2.6, 1e-15);
    EXPECT_EQ(a.hessian(1, 1), 2.0);
  }
  const State z(0.3, -0.5, 0.7, 0.9);
  double value = 0.0;
  State g;
  Matrix4 h;
  jet_derivatives(
      [](const auto& x) {
        using std::sqrt;
        return x[0] * x[0] * x[1] + sqrt(1.0 + x[2] * x[2]) / (2.0 + x[3] * x[3]);
      },
      z, &value, &g, &h);
  const double r = std::sqrt(1.0 + z[2] * z[2]);
  const double d = 2.0 + z[3] * z[3];
  EXPECT_NEAR(value, z[0] * z[0] * z[1] + r / d, 1e-15);
  EXPECT_NEAR(g[3], -r * 2 * z[3] / (d * d), 1e-15);
  EXPECT_NEAR(h(0, 0), 2 * z[1], 1e-15);
  EXPECT_NEAR(h(0, 1), 2 * z[0], 1e-15);
  EXPECT_EQ(h(0, 2), 0.0);
  EXPECT_NEAR(h(2, 2), 1.0 / (r * r * r * d), 1e-14);
  EXPECT_NEAR(h(2, 3), -z[2] / r * 2 * z[3] / (d * d), 1e-14);
  EXPECT_NEAR(h(3, 3), r * (8 * z[3] * z[3] - 2 * d) / (d * d * d), 1e-14);
}

TEST(Jet, ComparesByValueAndIndexesTheUpperTriangle) {
  const autodiff::Jet a = autodiff::Jet::variable(1.0, 2), b(2.0);
  EXPECT_TRUE(a < b && b > a && a <= b && b >= a && a != b && !(a == b));
  EXPECT_EQ(a.gradient()[2], 1.0);
  EXPECT_EQ(autodiff::Jet::index(0, 0), 0u);
  EXPECT_EQ(autodiff::Jet::index(3, 0), 3u);
  EXPECT_EQ(autodiff::Jet::index(1, 1), 4u);
  EXPECT_EQ(autodiff::Jet::index(3, 3), 9u);
}

}  // namespace
}  // namespace escape
