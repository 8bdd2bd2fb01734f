// The N-DOF linear trace on a section: for N = 2 the ellipse of LinearTransitionBoundary; in
// 3 and 4 DOF (tube and ellipsoid) a Monte Carlo check of 10^5 initial conditions of energy h
// on the section, classified by the trace (inside: transit) and by the exact linear flow
// (matrix exponential): no disagreement farther than 1e-9 from the boundary; bad input.

#include "escape/core/linear_section_trace.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <map>
#include <random>
#include <stdexcept>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>
#include <vector>

#include "escape/core/format.hpp"
#include "escape/core/linear_geometry_inputs.hpp"
#include "escape/core/model_registry.hpp"
#include "escape/core/model_system.hpp"
#include "escape/core/saddle.hpp"
#include "escape/core/section.hpp"
#include "escape/core/transition_boundary.hpp"
#include "mechanical_saddle.hpp"

namespace escape {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// Where the exact linear flow takes dz0: the sign of the neck coordinate after a long time
// (+1: escaped to the right, -1: to the left).
int linear_fate(const MatrixXd& propagator, const VectorXd& dz0) {
  return (propagator * dz0)[0] > 0.0 ? 1 : -1;
}

void monte_carlo(int n, double c, unsigned seed) {
  const testing::MechanicalSaddle s = testing::mechanical_saddle(n, c, seed);
  const SymplecticNormalForm nf = symplectic_normal_form(s.M, s.D);
  const double h = 0.01, d = -0.05;
  const SectionTrace t =
      linear_section_trace(s.hessian, s.M + s.D, transit_functional(nf), 0, d, h);
  ASSERT_FALSE(t.empty) << t.reason;
  EXPECT_EQ(t.toward_saddle_fraction, 1.0);
  EXPECT_EQ(t.ellipsoid.dimension(), 2 * n - 2);
  const double rate = nf.damped.damped ? nf.damped.beta1 : nf.lambda;
  const MatrixXd propagator = (MatrixXd(s.M + s.D) * (40.0 / rate)).exp();

  // Uniform in the box around the trace, 1.3 x its extent along each free coordinate, until
  // 10^5 of them have a state of energy h moving towards the saddle.
  const MatrixXd inverse_shape = t.ellipsoid.shape.inverse();
  std::mt19937 rng(seed + 1000u);
  std::uniform_real_distribution<double> unit(-1.3, 1.3);
  int classified = 0, inside = 0, disagreements = 0, near = 0;
  for (long tries = 0; classified < 100000 && tries < 5000000; ++tries) {
    VectorXd x(2 * n - 2);
    for (int i = 0; i < x.size(); ++i) {
      x[i] = t.ellipsoid.center[i] + unit(rng) * std::sqrt(inverse_shape(i, i));
    }
    const std::optional<VectorXd> dz = close_linear_energy(s.hessian, s.M + s.D, 0, d, x, h);
    if (!dz) continue;  // no state of energy h there moves towards the saddle
    ++classified;
    const double level = t.ellipsoid.level(x);
    const bool transit = level < 1.0;
    inside += transit ? 1 : 0;
    if (std::abs(level - 1.0) <= 1e-9) {
      ++near;
      continue;
    }
    if (transit != (linear_fate(propagator, *dz) > 0)) ++disagreements;
  }
  EXPECT_EQ(disagreements, 0) << "N = " << n << ", c = " << c;
  EXPECT_EQ(classified, 100000);
  EXPECT_GT(inside, 2000);  // both outcomes are well sampled
  EXPECT_GT(classified - inside, 2000);
  EXPECT_LT(near, 10);
}

TEST(LinearSectionTrace, MonteCarloAgreesWithTheExactLinearFlowInThreeAndFourDof) {
  monte_carlo(3, 0.0, 1u);  // conservative: the tube
  monte_carlo(3, 0.2, 2u);  // damped: the ellipsoid
  monte_carlo(4, 0.15, 3u);
}

TEST(LinearSectionTrace, InTwoDofIsTheEllipseOfTheLinearBoundary) {
  for (const std::map<std::string, std::string>& settings :
       {std::map<std::string, std::string>{{"omega", "1"}, {"c_d", "0.5"}},
        std::map<std::string, std::string>{{"omega", "1"}, {"c_d", "0"}}}) {
    const ModelEntry& entry = find_model("ball");
    const ParameterValues values = entry.resolve(settings);
    const auto system = entry.make_two_dof_system(values);
    const TwoDofSaddle saddle =
        analyze_saddle(*system, State(find_equilibrium(entry, values, "saddle").guess));
    const double h = 0.01;
    const LinearTransitionBoundary boundary(saddle.linearization, saddle.normal_form, h);
    const SectionPlane section = parse_section("dx=-0.02", {"x", "y", "px", "py"}, saddle.state());
    const TwoDofSectionTrace two = boundary.trace(section);
    ASSERT_FALSE(two.empty);

    const TwoDofLinearization& lin = saddle.linearization;
    const SymplecticNormalForm nf = symplectic_normal_form(lin.M, lin.D);
    const SectionTrace n = linear_section_trace(lin.hessian, lin.A, transit_functional(nf), 0,
                                                section.displacement, h);
    ASSERT_FALSE(n.empty);
    ASSERT_EQ(n.free, (std::vector<int>{1, 3}));  // y, py: the section's u, v
    EXPECT_LT((n.ellipsoid.center - two.ellipse.center).norm(), 1e-12);
    EXPECT_NEAR(n.ellipsoid.semi_axes[0], two.ellipse.semi_axes()[0], 1e-12);
    EXPECT_NEAR(n.ellipsoid.semi_axes[1], two.ellipse.semi_axes()[1], 1e-12);
    EXPECT_NEAR(n.ellipsoid.volume(), two.ellipse.area(), 1e-12 * two.ellipse.area());
    EXPECT_EQ(n.toward_saddle_fraction, two.toward_saddle_fraction);
  }
}

TEST(LinearSectionTrace, SaysWhenTheBoundaryDoesNotReachTheSectionAndRefusesBadInput) {
  const testing::MechanicalSaddle s = testing::mechanical_saddle(3, 0.2, 4u);
  const SymplecticNormalForm nf = symplectic_normal_form(s.M, s.D);
  const VectorXd l = transit_functional(nf);
  const MatrixXd A = s.M + s.D;
  const SectionTrace far = linear_section_trace(s.hessian, A, l, 0, -10.0, 0.01);
  EXPECT_TRUE(far.empty);
  EXPECT_NE(far.reason.find("does not reach"), std::string::npos);
  EXPECT_THROW(linear_section_trace(s.hessian, A, l, 3, -0.03, 0.01), std::invalid_argument);
  EXPECT_THROW(linear_section_trace(s.hessian, A, l, 0, -0.03, 0.0), std::invalid_argument);
  EXPECT_THROW(linear_section_trace(s.hessian, A, l, 0, -0.03, std::nan("")),
               std::invalid_argument);
  EXPECT_THROW(linear_section_trace(s.hessian, A, VectorXd::Zero(4), 0, -0.03, 0.01),
               std::invalid_argument);
  EXPECT_THROW(linear_section_trace(s.hessian, MatrixXd::Zero(4, 4), l, 0, -0.03, 0.01),
               std::invalid_argument);
  EXPECT_THROW(close_linear_energy(s.hessian, A, 0, -0.03, VectorXd::Zero(3), 0.01),
               std::invalid_argument);
}

// The trace refuses an energy whose geometry a double cannot hold (lengths ~ sqrt(h), volumes
// ~ h^(n/2), shapes ~ 1 / h), naming the energy, and a point count outside 3 .. 10^6; a tiny
// energy whose trace is empty is that result, not an error.
TEST(LinearSectionTrace, RefusesAnEnergyOutOfTheModelsScaleAndBadPointCounts) {
  const testing::MechanicalSaddle s = testing::mechanical_saddle(3, 0.2, 4u);
  const VectorXd l = transit_functional(symplectic_normal_form(s.M, s.D));
  const MatrixXd A = s.M + s.D;
  for (const double h : {1e308, 1.7e308}) {
    try {
      linear_section_trace(s.hessian, A, l, 0, -0.03, h);
      ADD_FAILURE() << "energy " << h << " accepted";
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("energy " + format_number(h) + ": the trace's"), std::string::npos)
          << what;
      EXPECT_NE(what.find("is not a finite number"), std::string::npos) << what;
    }
  }
  // Through the saddle a tiny energy still reaches the section, and the shape ~ 1 / h is inf.
  EXPECT_THROW(linear_section_trace(s.hessian, A, l, 0, 0.0, 1e-320), std::invalid_argument);
  const SectionTrace tiny = linear_section_trace(s.hessian, A, l, 0, -0.03, 1e-320);
  EXPECT_TRUE(tiny.empty);
  EXPECT_TRUE(trace_points(tiny, 5).empty());
  const SectionTrace t = linear_section_trace(s.hessian, A, l, 0, -0.03, 0.01);
  EXPECT_EQ(trace_points(t, 3).size(), 3u);
  EXPECT_EQ(trace_points(t, kMaxSamplePoints).size(), static_cast<std::size_t>(kMaxSamplePoints));
  for (const int count : {2, 0, -1, kMaxSamplePoints + 1}) {
    try {
      trace_points(t, count);
      ADD_FAILURE() << "points " << count << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("points must be"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("got " + format_number(count)), std::string::npos);
    }
  }
  EXPECT_THROW(trace_points(tiny, 2), std::invalid_argument);  // checked even when empty
  EXPECT_THROW(linear_section_trace(s.hessian, A, l, 0, -0.03, 0.01, 2), std::invalid_argument);
}

}  // namespace
}  // namespace escape
