// The default neck of the bisection: factor x the section's reach, but never into a well or
// past a singularity of the model, so that orbits falling into a well are classified instead
// of staying undecided in a neck that contains it.

#include "escape/manifolds/neck_width.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "escape/core/model_registry.hpp"
#include "escape/core/model_system.hpp"
#include "escape/core/section.hpp"
#include "escape/manifolds/bisection_boundary.hpp"
#include "escape/manifolds/transit_problem.hpp"

namespace escape {
namespace {

// A particle in a periodic potential: H = |p|^2 / 2 + a cos(k x) + omega^2 y^2 / 2 with
// damping Q = -c p. The origin is a saddle (a cosine hilltop) between wells at x = +-pi / k:
// the wells are close to the saddle for large k.
struct CosineWells {
  double a = 1.0, k = 2.0, omega = 1.3, c = 0.2;

  template <class T>
  T hamiltonian(const Vector2T<T>& q, const Vector2T<T>& p) const {
    return 0.5 * p.dot(p) + a * cos(k * q[0]) + 0.5 * omega * omega * q[1] * q[1];
  }
  template <class T>
  Vector2T<T> generalized_force(const Vector2T<T>& /*q*/, const Vector2T<T>& p) const {
    return T(-c) * p;
  }
};

TransitProblem cosine_problem(double section_dx, double energy) {
  std::shared_ptr<const DynamicalSystem> system = make_system(CosineWells());
  const Saddle saddle = analyze_saddle(*system, Eigen::VectorXd::Zero(4));
  const SectionPlane plane = make_section(0, section_dx, {"x", "y", "px", "py"});
  return TransitProblem(system, saddle, plane, energy);
}

TEST(NeckWidth, StopsHalfWayToTheNearestWell) {
  const TransitProblem problem = cosine_problem(-0.4, 0.05);
  const NeckWidth w = problem.neck_width();
  const double well = std::numbers::pi / 2.0;  // x of the wells; xi = x at rest here
  ASSERT_TRUE(w.turn_plus.has_value());
  ASSERT_TRUE(w.turn_minus.has_value());
  // The turn is located to a quarter of the section's reach.
  EXPECT_NEAR(*w.turn_plus, well, 0.25 * w.reach + 1e-9);
  EXPECT_NEAR(*w.turn_minus, well, 0.25 * w.reach + 1e-9);
  EXPECT_LT(w.half_width, TransitProblem::kNeckWidthFactor * w.reach);
  EXPECT_NEAR(w.half_width, 0.5 * *w.turn_minus, 1e-12);
  EXPECT_GT(w.half_width, w.reach);  // the section stays inside
  EXPECT_NE(w.reason.find("half way"), std::string::npos) << w.reason;
  EXPECT_EQ(problem.neck().half_width, w.half_width);
}

// Wells with walls that rise for ever: H = |p|^2 / 2 + (x^2 - d^2)^2 / (4 d^2) + omega^2 y^2 / 2
// + e x^2 y^2 with damping Q = -c p; the saddle at the origin, the wells at x = +-d. An orbit
// that falls into a well is captured there.
struct WalledWells {
  double d = 0.8, omega = 1.7, e = 0.3, c = 0.2;

  template <class T>
  T hamiltonian(const Vector2T<T>& q, const Vector2T<T>& p) const {
    const T x2 = q[0] * q[0];
    return 0.5 * p.dot(p) + (x2 - d * d) * (x2 - d * d) / (4.0 * d * d) +
           0.5 * omega * omega * q[1] * q[1] + e * x2 * q[1] * q[1];
  }
  template <class T>
  Vector2T<T> generalized_force(const Vector2T<T>& /*q*/, const Vector2T<T>& p) const {
    return T(-c) * p;
  }
};

TEST(NeckWidth, TheDefaultNeckClassifiesEveryRayWhereAWideOneCannot) {
  std::shared_ptr<const DynamicalSystem> system = make_system(WalledWells());
  const Saddle saddle = analyze_saddle(*system, Eigen::VectorXd::Zero(4));
  const TransitProblem problem(system, saddle, make_section(0, -0.25, {"x", "y", "px", "py"}),
                               0.02);
  const NeckWidth w = problem.neck_width();
  ASSERT_TRUE(w.turn_minus.has_value()) << w.reason;
  EXPECT_NEAR(*w.turn_minus, 0.8, 0.25 * w.reach + 1e-9);
  BisectionOptions options;
  options.rays = 12;
  options.tolerance = 1e-8;
  options.threads = 1;
  const TransitBoundary found = bisection_boundary(problem, options);
  EXPECT_EQ(found.stop, BoundaryStop::kComplete) << found.message;
  // 5 x the reach reaches past the wells: the orbits captured by a well never leave the
  // neck, and the bisection cannot even start.
  const double reach = problem.neck_reach().extent();
  ASSERT_GT(TransitProblem::kNeckWidthFactor * reach, 0.8);
  options.neck.half_width = TransitProblem::kNeckWidthFactor * reach;
  try {
    const TransitBoundary wide = bisection_boundary(problem, options);
    EXPECT_NE(wide.stop, BoundaryStop::kComplete);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("undecided"), std::string::npos) << e.what();
  }
}

TEST(NeckWidth, FarWellsLeaveTheDefaultAsItWas) {
  // Close to the saddle the wells are far in units of the reach: factor x reach stands.
  const TransitProblem problem = cosine_problem(-0.02, 0.001);
  const NeckWidth w = problem.neck_width();
  EXPECT_EQ(w.half_width, TransitProblem::kNeckWidthFactor * w.reach);
  EXPECT_FALSE(w.turn_plus.has_value());
  EXPECT_FALSE(w.turn_minus.has_value());
}

TEST(NeckWidth, AThreeBodyPrimaryBoundsTheNeck) {
  // Near L1 of the Earth-Moon problem at a high energy, 5 x the reach would pass the Moon
  // (at x = 1 - mu, 0.15 from L1); the neck stops half way to it.
  const ModelEntry& model = find_model("pcr3bp");
  const ParameterValues values = model.resolve({{"preset", "earth-moon"}});
  const TransitProblem problem =
      make_transit_problem(model, values, "L1", "dx=0.05", 0.05, EnergyMode::kFull);
  const NeckWidth w = problem.neck_width();
  const double mu = values.real("mu");
  const double l1 = problem.saddle().state()[0];
  const double moon = 1.0 - mu - l1;  // distance from L1 along x
  ASSERT_TRUE(w.turn_plus.has_value()) << w.reason;
  EXPECT_LT(*w.turn_plus, 1.3 * moon);
  EXPECT_GT(*w.turn_plus, 0.7 * moon);
  EXPECT_LT(w.half_width, TransitProblem::kNeckWidthFactor * w.reach);
  EXPECT_GT(w.half_width, w.reach);
}

TEST(NeckWidth, RejectsBadInput) {
  const TransitProblem problem = cosine_problem(-0.4, 0.05);
  EXPECT_THROW(problem.neck_width(1.0), std::invalid_argument);
  EXPECT_THROW(problem.neck_width(std::nan("")), std::invalid_argument);
}

}  // namespace
}  // namespace escape
