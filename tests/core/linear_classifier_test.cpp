// Monte Carlo check of the linear classification against the exact linear flow
// exp(A t) dz: an orbit is a right-going transit when its neck coordinate is negative far
// in the past and positive far in the future, and so on.

#include "escape/core/linear_classifier.hpp"

#include <gtest/gtest.h>

#include <random>
#include <unsupported/Eigen/MatrixFunctions>

#include "test_support.hpp"

namespace escape {
namespace {

struct Case {
  const char* name;
  double omega, c_d;
};

class LinearClassifierMonteCarlo : public ::testing::TestWithParam<Case> {};

LinearOutcome exact_outcome(const Matrix4& past, const Matrix4& future, const State& dz) {
  const double before = (past * dz)[0];
  const double after = (future * dz)[0];
  if (before < 0 && after > 0) return LinearOutcome::kTransitRight;
  if (before > 0 && after < 0) return LinearOutcome::kTransitLeft;
  return LinearOutcome::kNonTransit;
}

TEST_P(LinearClassifierMonteCarlo, AgreesWithTheMatrixExponentialOutsideABand) {
  const Case c = GetParam();
  const TwoDofLinearization lin = testing::linearize_ball(testing::ball(c.omega, c.c_d));
  const SaddleNormalForm nf = compute_normal_form(lin);
  const LinearClassifier classifier(nf, 0.0);
  const TwoDofDampedSpectrum& s = nf.damped;
  ASSERT_GT(s.beta2, s.delta) << "backward dominance needs beta2 > delta";
  // Times at which the dominant saddle term beats everything else by a factor e^30.
  const Matrix4 future = (lin.A * (30.0 / (s.beta1 + s.delta))).exp();
  const Matrix4 past = (lin.A * (-30.0 / (s.beta2 - s.delta))).exp();

  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> position(-0.01, 0.01), momentum(-0.1, 0.1);
  const double band = 1e-6;
  int disagreements = 0, in_band = 0, transits = 0;
  const int samples = 10000;
  for (int i = 0; i < samples; ++i) {
    const State dz(position(rng), position(rng), momentum(rng), momentum(rng));
    const SaddleCoefficients k = classifier.coefficients(dz);
    const bool near_boundary =
        std::abs(k.unstable) < band * dz.norm() * classifier.unstable_functional().norm() ||
        std::abs(k.stable) < band * dz.norm() * classifier.stable_functional().norm();
    const LinearOutcome predicted = classifier.classify(dz);
    if (predicted == LinearOutcome::kTransitRight || predicted == LinearOutcome::kTransitLeft) {
      ++transits;
    }
    if (near_boundary) {
      ++in_band;
      continue;
    }
    if (predicted != exact_outcome(past, future, dz)) ++disagreements;
  }
  EXPECT_EQ(disagreements, 0) << c.name;
  EXPECT_GT(transits, samples / 20) << c.name << ": the sample should contain transits";
  RecordProperty("in_band", in_band);
  RecordProperty("transits", transits);
}

INSTANTIATE_TEST_SUITE_P(BallCases, LinearClassifierMonteCarlo,
                         ::testing::Values(Case{"stationary_conservative", 0.0, 0.0},
                                           Case{"stationary_dissipative", 0.0, 0.5},
                                           Case{"rotating_conservative", 1.0, 0.0},
                                           Case{"rotating_dissipative", 1.0, 0.5}),
                         [](const ::testing::TestParamInfo<Case>& param_info) {
                           return std::string(param_info.param.name);
                         });

TEST(LinearClassifier, ConservativeSignsFollowThePaper) {
  const SaddleNormalForm nf = testing::ball_normal_form(testing::ball(0.0, 0.0));
  const LinearClassifier classifier(nf);
  auto at = [&](double q1, double p1) {
    return classifier.classify(nf.from_normal(State(q1, 0.01, p1, 0.0)));
  };
  EXPECT_EQ(at(1e-3, 1e-3), LinearOutcome::kTransitRight);
  EXPECT_EQ(at(-1e-3, -1e-3), LinearOutcome::kTransitLeft);
  EXPECT_EQ(at(1e-3, -1e-3), LinearOutcome::kNonTransit);
  EXPECT_EQ(at(0.0, 1e-3), LinearOutcome::kAsymptotic);
}

}  // namespace
}  // namespace escape
