#include "escape/manifolds/configuration_transit_region.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "escape/core/configuration_region.hpp"
#include "escape/core/model_registry.hpp"
#include "escape/core/model_system.hpp"
#include "escape/core/models/linearized_model.hpp"
#include "escape/core/transition_boundary.hpp"
#include "escape/manifolds/boundary_comparison.hpp"

namespace escape {
namespace {

// The PCR3BP with external drag at the shifted L1 (the paper's section 5.3), or its
// linearization run as a nonlinear model.
struct DragCase {
  std::unique_ptr<TwoDofSystem> system;
  Saddle general;
  TwoDofSaddle saddle;  // its fixed-size form, for the linear geometry

  explicit DragCase(bool linear) {
    const ModelEntry& entry = find_model("pcr3bp");
    const ParameterValues values =
        resolve_parameters(entry.name, entry.parameters, {{"drag", "external"}, {"c_h", "0.05"}});
    auto full = entry.make_two_dof_system(values);
    const TwoDofSaddle s =
        analyze_saddle(*full, State(find_equilibrium(entry, values, "L1").guess));
    system = linear ? make_two_dof_system(LinearizedModel(s.linearization)) : std::move(full);
    general =
        analyze_saddle(static_cast<const DynamicalSystem&>(*system), Eigen::VectorXd(s.state()));
    saddle = two_dof_saddle(general);
  }

  Ellipse2 ellipse_of_transition(double h) const {
    const ConfigurationRegion r =
        configuration_region(LinearTransitionBoundary(saddle.linearization, saddle.normal_form, h));
    EXPECT_EQ(r.shape, RegionShape::kEllipse);
    return r.ellipse;
  }

  NeckClassifier neck(double h) const {
    NeckOptions o;
    o.half_width = 3.0 * ellipse_of_transition(h).semi_axes()[0];
    return NeckClassifier(*system, general, o);
  }
};

TEST(PositionEnergy, MomentaHaveTheEnergyAndEndAtTheZeroVelocityCurve) {
  const DragCase c(false);
  const double h = 1e-4;
  for (EnergyMode mode : {EnergyMode::kQuadratic, EnergyMode::kFull}) {
    const PositionEnergy e(*c.system, c.general, h, mode);
    const Eigen::Vector2d dx(-0.004, 0.002);
    const auto m = e.momenta(dx);
    ASSERT_TRUE(m.has_value());
    for (double psi : {0.0, 1.0, 2.5, 4.0}) {
      EXPECT_NEAR(e.energy_of(e.state(dx, m->momentum(psi))), h, 1e-12) << to_string(mode);
    }
    // The minimum over the momenta is at the centre: E there is h - kinetic.
    EXPECT_NEAR(e.energy_of(e.state(dx, m->center)), h - m->kinetic, 1e-12);
    // Far along the stable direction of the potential (y) there is no momentum of energy h.
    EXPECT_FALSE(e.momenta(Eigen::Vector2d(0.0, 0.05)).has_value());
  }
  EXPECT_THROW(PositionEnergy(*c.system, c.general, 0.0, EnergyMode::kFull), std::invalid_argument);
}

// On the linearized model the region is exactly the ellipse of transition.
TEST(ConfigurationTransitRegion, EqualsTheEllipseOfTransitionOnTheLinearizedModel) {
  const DragCase c(true);
  const double h = 1e-4;
  TransitRegionOptions options;
  options.rays = 8;
  options.tolerance = 1e-9;
  const TransitRegion region =
      configuration_transit_region(*c.system, c.general, c.neck(h), h, EnergyMode::kQuadratic,
                                   c.ellipse_of_transition(h), options);
  EXPECT_EQ(region.summary.rays_ok, 8) << region.summary.BriefReport();
  EXPECT_EQ(region.summary.undecided, 0);
  for (const TransitRegionRay& ray : region.rays) {
    EXPECT_NEAR(ray.radius, 1.0, 1e-6) << "ray at " << ray.angle << ": " << ray.failure;
    // The tip is a stable asymptotic state: k1 = 0 there.
    const State dz = ray.state - c.saddle.state();
    EXPECT_NEAR(c.saddle.normal_form.damped.unstable_left.dot(dz) / dz.norm(), 0.0, 1e-4);
  }
}

// On the nonlinear PCR3BP at a small energy the region is close to the linear ellipse; on
// the left of the saddle the rare exit is the right one (transit), on the right the left.
// With the quadratic energy the cubic terms of the potential (dominated by -mu / r2, the
// nearby Jupiter) add energy on the side away from Jupiter and remove it on its side: the
// region reaches further than the ellipse on the left and less far on the right. (At
// h = 1e-6 the extra energy at the far left exceeds h and the region runs out of the neck:
// docs/nonlinear.md.)
TEST(ConfigurationTransitRegion, NonlinearRegionIsCloseToTheLinearOneAtSmallEnergy) {
  const DragCase c(false);
  const double h = 1e-8;
  const Ellipse2 ellipse = c.ellipse_of_transition(h);
  TransitRegionOptions options;
  options.rays = 8;
  options.tolerance = 1e-7;
  const TransitRegion region = configuration_transit_region(
      *c.system, c.general, c.neck(h), h, EnergyMode::kQuadratic, ellipse, options);
  ASSERT_EQ(region.summary.rays_ok, 8) << region.summary.BriefReport();
  const TransitRegionRay* left = &region.rays.front();
  const TransitRegionRay* right = &region.rays.front();
  for (const TransitRegionRay& ray : region.rays) {
    EXPECT_NEAR(ray.radius, 1.0, 0.15) << "ray at " << ray.angle;  // measured: -6.5 %, +9.6 %
    if (std::abs(ray.point[0]) > 0.5 * ellipse.semi_axes()[1]) {
      EXPECT_EQ(ray.minority_exit, ray.point[0] < 0.0 ? 1 : -1) << "ray at " << ray.angle;
    }
    if (ray.point[0] < left->point[0]) left = &ray;
    if (ray.point[0] > right->point[0]) right = &ray;
  }
  EXPECT_GT(left->radius, 1.02);
  EXPECT_LT(right->radius, 0.98);
}

TEST(ConfigurationTransitRegion, RejectsInvalidOptions) {
  const DragCase c(true);
  TransitRegionOptions options;
  options.rays = 2;
  EXPECT_THROW(
      configuration_transit_region(*c.system, c.general, c.neck(1e-4), 1e-4, EnergyMode::kQuadratic,
                                   c.ellipse_of_transition(1e-4), options),
      std::invalid_argument);
  options = TransitRegionOptions();
  options.search_half_width = 4.0;
  std::string why;
  EXPECT_FALSE(options.IsValid(&why));
  EXPECT_NE(why.find("search_half_width"), std::string::npos);
}

// The region lives in the position plane of a 2-DOF model: a 3-DOF saddle is refused by name.
TEST(PositionEnergy, NeedsTwoDegreesOfFreedom) {
  const ModelEntry& entry = find_model("cr3bp");
  const ParameterValues values = entry.resolve({{"preset", "sun-jupiter"}});
  const auto system = entry.make_system(values);
  const Saddle saddle = analyze_saddle(*system, find_equilibrium(entry, values, "L1").guess);
  try {
    const PositionEnergy energy(*system, saddle, 1e-4, EnergyMode::kFull);
    FAIL() << "a 3-DOF saddle was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("3 degrees of freedom"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace escape
