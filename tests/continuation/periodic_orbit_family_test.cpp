#include "escape/continuation/periodic_orbit_family.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>

#include "pendulum_problem.hpp"

namespace escape {
namespace {

using testing::kPi;
using testing::pendulum;
using testing::pendulum_period;
using testing::small_orbit;

// From small oscillations to E = 1.9 (amplitude 2.69 rad, period 2.6 times the linear one):
// the periods at the requested energies are the elliptic-integral ones, eps vanishes and the
// monodromy of the 1-DOF orbit has det 1 and the double multiplier 1.
TEST(continuationPeriodicOrbits, PendulumFamilyHasTheEllipticPeriods) {
  const PeriodicOrbitProblem p = pendulum(0);
  const PeriodicOrbitSolution start = small_orbit(p, 0.05);
  PeriodicFamilyOptions options;
  options.target = 1.9;
  options.report_parameters = {0.5, 1.0, 1.5, 1.9};
  const PeriodicFamily family = continue_periodic_family(p, start, options);
  ASSERT_EQ(family.summary.stop, PeriodicFamilyStop::kTargetReached)
      << family.summary.BriefReport();
  EXPECT_LT(family.summary.steps, 60) << family.summary.BriefReport();
  EXPECT_NEAR(family.orbits.back().parameter, 1.9, 1e-15);
  ASSERT_EQ(family.reported.size(), 4u);
  for (const PeriodicOrbitSolution& o : family.reported) {
    EXPECT_NEAR(o.period, pendulum_period(o.parameter), 1e-10 * o.period) << o.parameter;
    EXPECT_NEAR(p.integral(o.initial_state(), nullptr), o.parameter, 1e-12);
    EXPECT_NEAR(o.unfolding, 0.0, 1e-12);
    EXPECT_NEAR(o.initial_state()[0], 0.0, 1e-14);  // on the section
    const Eigen::MatrixXd m = collocation_monodromy(p, o);
    EXPECT_NEAR(m.determinant(), 1.0, 1e-9);
    EXPECT_NEAR(m.trace(), 2.0, 1e-6);
  }
  EXPECT_TRUE(family.folds.empty());
}

// The same engine in 6 dimensions: the oscillators at rest have the multipliers
// exp(+-i sqrt(2) T), exp(+-i sqrt(3) T) of the exact period.
TEST(continuationPeriodicOrbits, MultipliersInSixDimensions) {
  const PeriodicOrbitProblem p = pendulum(2);
  const PeriodicOrbitSolution start = small_orbit(p, 0.05);
  PeriodicFamilyOptions options;
  options.target = 1.0;
  const PeriodicFamily family = continue_periodic_family(p, start, options);
  ASSERT_EQ(family.summary.stop, PeriodicFamilyStop::kTargetReached)
      << family.summary.BriefReport();
  const PeriodicOrbitSolution& o = family.orbits.back();
  const double period = pendulum_period(1.0);
  EXPECT_NEAR(o.period, period, 1e-10 * period);
  EXPECT_LE(o.values.bottomRows(4).cwiseAbs().maxCoeff(), 1e-12);
  const Eigen::MatrixXd m = collocation_monodromy(p, o);
  ASSERT_EQ(m.rows(), 6);
  const Eigen::VectorXcd eig = m.eigenvalues();
  for (const double w : {std::sqrt(2.0), std::sqrt(3.0)}) {
    for (const double sign : {1.0, -1.0}) {
      const std::complex<double> expected = std::polar(1.0, sign * w * period);
      double nearest = INFINITY;
      for (Eigen::Index k = 0; k < eig.size(); ++k) {
        nearest = std::min(nearest, std::abs(eig[k] - expected));
      }
      EXPECT_LE(nearest, 1e-9) << "omega " << w << " sign " << sign;
    }
  }
}

TEST(continuationPeriodicOrbits, RejectsBadInput) {
  PeriodicOrbitProblem p = pendulum(0);
  const PeriodicOrbitSolution start = small_orbit(p, 0.05);
  PeriodicFamilyOptions options;
  options.target = start.parameter;
  EXPECT_THROW(continue_periodic_family(p, start, options), std::invalid_argument);
  options.target = 1.0;
  options.max_steps = 0;
  EXPECT_THROW(continue_periodic_family(p, start, options), std::invalid_argument);
  // Counts above what fits in memory are refused, naming the bound.
  options.max_steps = PeriodicFamilyOptions::kMaxSteps + 1;
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("max_steps = 10001 must be in [1, 10000]"), std::string::npos) << error;
  EXPECT_THROW(continue_periodic_family(p, start, options), std::invalid_argument);
  CollocationOptions collocation;
  collocation.intervals = 2;
  EXPECT_THROW(correct_periodic_orbit(p, start, start.parameter, collocation),
               std::invalid_argument);
  collocation.intervals = CollocationOptions::kMaxIntervals + 1;
  EXPECT_FALSE(collocation.IsValid(&error));
  EXPECT_NE(error.find("intervals = 1001 must be in [3, 1000]"), std::string::npos) << error;
  EXPECT_THROW(correct_periodic_orbit(p, start, start.parameter, collocation),
               std::invalid_argument);
  p.section_normal = Eigen::VectorXd::Zero(2);
  EXPECT_THROW(correct_periodic_orbit(p, start, start.parameter), std::invalid_argument);
  PeriodicOrbitProblem one = pendulum(0);
  one.dimension = 1;
  EXPECT_THROW(correct_periodic_orbit(one, start, start.parameter), std::invalid_argument);
}

// A field that fails is reported, not thrown or hidden.
TEST(continuationPeriodicOrbits, FailingFieldIsReported) {
  PeriodicOrbitProblem p = pendulum(0);
  const PeriodicOrbitSolution start = small_orbit(p, 0.05);
  p.field = [](const Eigen::VectorXd&, Eigen::VectorXd*, Eigen::MatrixXd*) { return false; };
  const PeriodicOrbitCorrection c = correct_periodic_orbit(p, start, start.parameter);
  EXPECT_EQ(c.stop, PeriodicOrbitStop::kEvaluationFailed);
  EXPECT_FALSE(c.message.empty());
}

}  // namespace
}  // namespace escape
