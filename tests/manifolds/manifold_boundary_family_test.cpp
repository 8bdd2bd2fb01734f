#include "escape/manifolds/manifold_boundary_family.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <stdexcept>

#include "escape/core/format.hpp"
#include "escape/core/model_system.hpp"
#include "escape/core/models/ball_on_surface.hpp"
#include "escape/manifolds/bisection_boundary.hpp"
#include "escape/manifolds/boundary_comparison.hpp"
#include "escape/manifolds/neck_classifier.hpp"
#include "manifold_test_support.hpp"

namespace escape {
namespace {

// The ball on the rotating surface (omega = 1), section x = -0.02, full energy.
TransitProblem rotating_ball(double c_d, double h) {
  const std::shared_ptr<const DynamicalSystem> system =
      make_system(BallOnSurface(testing::ball(1.0, c_d)));
  return TransitProblem(system, analyze_saddle(*system, Eigen::VectorXd::Zero(4)),
                        make_section(0, -0.02, {"x", "y", "px", "py"}), h);
}

double max_distance(const Curve& a, const Curve& b) {
  double worst = a.size() == b.size() ? 0.0 : 1.0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    worst = std::max(worst, (a[i] - b[i]).norm());
  }
  return worst;
}

// The largest distance, ray by ray in the member's normalized coordinates, between a
// member and the bisection boundary of its problem on the same rays (1 if bisection fails).
double distance_to_bisection(const TransitProblem& p, const ManifoldFamilyMember& m) {
  BisectionOptions bisection;
  bisection.rays = static_cast<int>(m.boundary.points.size());
  const TransitBoundary reference = bisection_boundary(p, bisection);
  if (reference.points_ok() != bisection.rays) return 1.0;
  return max_distance(normalize(m.boundary.curve(), m.reference),
                      normalize(reference.curve(), m.reference));
}

// Continued in h, every member is warm-started from the previous ones and is the curve an
// independent computation finds; the region grows with h.
TEST(ManifoldBoundaryFamily, EnergyFamilyFollowsTheBoundary) {
  ManifoldFamilyOptions options;
  options.boundary.points = 12;
  options.parameters = {0.01, 0.013, 0.016, 0.02};
  const ManifoldFamily family =
      continue_manifold_boundary([](double h) { return rotating_ball(0.5, h); }, options);
  std::cout << family.summary.BriefReport() << "\n";
  ASSERT_TRUE(family.summary.completed) << family.summary.BriefReport();
  ASSERT_EQ(family.members.size(), options.parameters.size());
  EXPECT_EQ(family.summary.warm_starts, 3) << family.summary.BriefReport();
  for (std::size_t i = 0; i < family.members.size(); ++i) {
    const ManifoldFamilyMember& m = family.members[i];
    std::cout << "  h = " << m.parameter << ": " << m.boundary.message << "\n";
    EXPECT_TRUE(m.requested);
    EXPECT_EQ(m.parameter, options.parameters[i]);
    if (i > 0) {
      EXPECT_GT(m.area, family.members[i - 1].area);
    }
    const TransitProblem p = rotating_ball(0.5, m.parameter);
    const TransitBoundary direct = stable_manifold_boundary(p, options.boundary);
    ASSERT_TRUE(direct.closed());
    EXPECT_LT(max_distance(normalize(direct.curve(), m.reference),
                           normalize(m.boundary.curve(), m.reference)),
              1e-8)  // both solved to 1e-10 from different predictors
        << "h = " << m.parameter;
  }
}

// Continued in the damping past the requested members, the family brackets where its
// boundary stops existing, to min_step, and says why; the region shrinks as c_d grows.
TEST(ManifoldBoundaryFamily, DampingFamilyBracketsWhereTheBoundaryEnds) {
  ManifoldFamilyOptions options;
  options.boundary.points = 12;
  options.boundary.points = 8;
  options.parameters = {3.0, 4.0, 5.0};
  options.beyond = 6.0;
  options.min_step = 0.05;
  const ManifoldFamily family =
      continue_manifold_boundary([](double c_d) { return rotating_ball(c_d, 0.01); }, options);
  std::cout << family.summary.BriefReport() << "\n";
  ASSERT_TRUE(family.summary.completed) << family.summary.BriefReport();
  ASSERT_TRUE(std::isfinite(family.summary.last_ok));
  EXPECT_GT(family.summary.first_failed, family.summary.last_ok);
  EXPECT_LE(family.summary.first_failed - family.summary.last_ok, options.min_step);
  EXPECT_GT(family.summary.last_ok, 5.0);
  EXPECT_FALSE(family.summary.failure.empty());
  for (std::size_t i = 1; i < family.members.size(); ++i) {
    EXPECT_GT(family.members[i].parameter, family.members[i - 1].parameter);
    EXPECT_LT(family.members[i].area, family.members[i - 1].area) << i;
  }
  EXPECT_EQ(family.members.back().parameter, family.summary.last_ok);
  // The requested members are the boundary bisection finds.
  for (const ManifoldFamilyMember& m : family.members) {
    if (!m.requested) continue;
    const TransitProblem p = rotating_ball(m.parameter, 0.01);
    const double d = distance_to_bisection(p, m);
    std::cout << "c_d = " << m.parameter << ": manifold vs bisection " << d << "\n";
    EXPECT_LT(d, 1e-6) << "c_d = " << m.parameter;
  }
}

// Continued in the external drag c_h of the PCR3BP (Sun-Jupiter, quadratic energy h = 1e-4 at
// the shifted L1, which moves with c_h): each member agrees with bisection.
TEST(ManifoldBoundaryFamily, Pcr3bpDragFamilyAgreesWithBisection) {
  ManifoldFamilyOptions options;
  options.boundary.points = 8;
  options.parameters = {0.03, 0.04, 0.05};
  auto build = [](double c_h) {
    testing::ModelCase c = testing::make_case(
        testing::Case{"pcr3bp",
                      "pcr3bp",
                      {{"mu", "9.537e-4"}, {"drag", "external"}, {"c_h", format_number(c_h)}},
                      "L1",
                      0,
                      -0.006,
                      1e-4,
                      EnergyMode::kQuadratic});
    return c.problem();
  };
  const ManifoldFamily family = continue_manifold_boundary(build, options);
  std::cout << family.summary.BriefReport() << "\n";
  ASSERT_TRUE(family.summary.completed) << family.summary.BriefReport();
  EXPECT_EQ(family.summary.warm_starts, 2);
  double previous_x = 0.0;
  for (const ManifoldFamilyMember& m : family.members) {
    const TransitProblem p = build(m.parameter);
    if (&m != &family.members.front()) {
      EXPECT_GT(std::abs(p.saddle().state()[0] - previous_x), 1e-5);  // the saddle moves
    }
    previous_x = p.saddle().state()[0];
    const double d = distance_to_bisection(p, m);
    std::cout << "c_h = " << m.parameter << ": manifold vs bisection " << d << "\n";
    EXPECT_LT(d, 1e-6) << "c_h = " << m.parameter;
  }
}

TEST(ManifoldBoundaryFamily, InvalidOptionsAreRejected) {
  const ManifoldFamilyBuilder builder = [](double h) { return rotating_ball(0.5, h); };
  ManifoldFamilyOptions options;
  EXPECT_THROW(continue_manifold_boundary(builder, options), std::invalid_argument);  // empty
  options.parameters = {0.01, 0.02, 0.015};
  try {
    continue_manifold_boundary(builder, options);
    FAIL() << "non-monotone parameters accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("monotone"), std::string::npos) << e.what();
  }
  options.parameters = {0.01, 0.02};
  options.beyond = 0.005;  // behind the last
  EXPECT_THROW(continue_manifold_boundary(builder, options), std::invalid_argument);
  options.beyond = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(continue_manifold_boundary(ManifoldFamilyBuilder{}, options), std::invalid_argument);
}

// A first member that cannot be computed stops the family with the reason.
TEST(ManifoldBoundaryFamily, FailingFirstMemberIsReported) {
  ManifoldFamilyOptions options;
  options.boundary.points = 8;
  options.parameters = {20.0};  // c_d = 20: no linear trace on this section at h = 0.01
  const ManifoldFamily family =
      continue_manifold_boundary([](double c_d) { return rotating_ball(c_d, 0.01); }, options);
  EXPECT_FALSE(family.summary.completed);
  EXPECT_TRUE(family.members.empty());
  EXPECT_EQ(family.summary.stop, ManifoldFamilyStop::kFirstMemberFailed);
  EXPECT_NE(family.summary.message.find("first member failed"), std::string::npos)
      << family.summary.message;
}

}  // namespace
}  // namespace escape
