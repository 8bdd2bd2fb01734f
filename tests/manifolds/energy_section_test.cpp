#include "escape/manifolds/energy_section.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

#include "escape/core/hyper_ellipsoid.hpp"
#include "escape/core/linear_section_trace.hpp"
#include "escape/core/model_registry.hpp"
#include "escape/core/model_system.hpp"
#include "manifold_test_support.hpp"

namespace escape {
namespace {

TEST(EnergySection, FullModeClosesTheEnergyTowardsTheSaddle) {
  const testing::SaddleCase c(testing::ball(1.0, 0.3), 0.01, -0.02, false);
  const EnergySection section(*c.system, c.general, c.plane, 0.01, EnergyMode::kFull);
  for (double u : {-0.01, 0.0, 0.005}) {
    for (double v : {-0.05, 0.0, 0.03}) {
      const auto z = section.state(u, v);
      ASSERT_TRUE(z.has_value()) << u << " " << v;
      EXPECT_NEAR((*z)[0], -0.02, 1e-15);
      EXPECT_NEAR((*z)[1], u, 1e-15);
      EXPECT_NEAR((*z)[3], v, 1e-15);
      EXPECT_NEAR(c.system->hamiltonian(*z) - c.system->hamiltonian(c.saddle.state()), 0.01, 1e-14);
      EXPECT_GT(c.system->vector_field(*z)[0], 0.0);  // moving right, towards the saddle
    }
  }
  EXPECT_FALSE(section.state(0.5, 0.0).has_value());  // far up the hill: forbidden
}

TEST(EnergySection, QuadraticModeIsTheLinearClosure) {
  const testing::SaddleCase c(testing::ball(0.0, 0.0), 0.01, -0.02, false);
  const EnergySection section(*c.system, c.general, c.plane, 0.01, EnergyMode::kQuadratic);
  const auto z = section.state(0.004, 0.02);
  ASSERT_TRUE(z.has_value());
  EXPECT_NEAR(c.saddle.linearization.quadratic_energy(*z - c.saddle.state()), 0.01, 1e-15);
  EXPECT_NEAR(section.energy_of(*z), 0.01, 1e-15);
  EXPECT_THROW(EnergySection(*c.system, c.general, c.plane, 0.0, EnergyMode::kFull),
               std::invalid_argument);
  EXPECT_THROW(parse_energy_mode("linear"), std::invalid_argument);
}

using Eigen::VectorXd;

struct SectionCase {
  std::unique_ptr<DynamicalSystem> system;
  Saddle saddle;
  SectionTrace trace;
};

SectionCase section_case(const char* model, const char* equilibrium,
                         const std::map<std::string, std::string>& settings, double d, double h) {
  const ModelEntry& entry = find_model(model);
  const ParameterValues values = entry.resolve(settings);
  SectionCase s;
  s.system = entry.make_system(values);
  s.saddle = analyze_saddle(*s.system, find_equilibrium(entry, values, equilibrium).guess);
  const Linearization& lin = s.saddle.linearization;
  s.trace =
      linear_section_trace(lin.hessian, lin.A, transit_functional(s.saddle.normal_form), 0, d, h);
  return s;
}

// Full mode on the spatial CR3BP: every state is on the section, at the energy, with the free
// coordinates asked for, and moving towards the saddle; quadratic mode is the linear closure.
TEST(EnergySection, ClosesTheFullEnergyOnTheSectionInThreeDof) {
  const double h = 1e-4, d = -0.01;
  const SectionCase s = section_case("cr3bp", "L1", {}, d, h);
  ASSERT_FALSE(s.trace.empty);
  const EnergySection full(*s.system, s.saddle, 0, d, h, EnergyMode::kFull);
  const EnergySection quadratic(*s.system, s.saddle, 0, d, h, EnergyMode::kQuadratic);
  const Linearization& lin = s.saddle.linearization;
  const VectorXd& eq = s.saddle.state();
  int checked = 0;
  for (const VectorXd& x : s.trace.ellipsoid.sample(32)) {
    const std::optional<VectorXd> z = full.state(x);
    ASSERT_TRUE(z.has_value());
    EXPECT_NEAR(full.energy_of(*z), h, 1e-15);
    EXPECT_NEAR(s.system->hamiltonian(*z) - s.system->hamiltonian(eq), h, 1e-15);
    EXPECT_EQ((*z)[0], eq[0] + d);
    for (std::size_t k = 0; k < s.trace.free.size(); ++k) {
      EXPECT_NEAR((*z)[s.trace.free[k]] - eq[s.trace.free[k]], x[static_cast<Eigen::Index>(k)],
                  1e-15);
    }
    EXPECT_GT(s.system->vector_field(*z)[0], 0.0);
    const std::optional<VectorXd> zq = quadratic.state(x);
    ASSERT_TRUE(zq.has_value());
    EXPECT_LT((*zq - eq - *close_linear_energy(lin.hessian, lin.A, 0, d, x, h)).norm(), 1e-15);
    EXPECT_NEAR(quadratic.energy_of(*zq), h, 1e-15);
    // The cubic terms move the closed momentum by O(d^3 / p) ~ 1e-4 relative.
    EXPECT_GT(std::abs((*z)[3] - (*zq)[3]), 0.0);
    ++checked;
  }
  EXPECT_EQ(checked, 32);
  const VectorXd far = 10.0 * s.trace.ellipsoid.semi_axes[0] * VectorXd::Ones(4);
  EXPECT_FALSE(full.state(far).has_value());  // energetically forbidden
  EXPECT_THROW(full.state(VectorXd::Zero(2)), std::invalid_argument);
  EXPECT_THROW(EnergySection(*s.system, s.saddle, 0, d, 0.0, EnergyMode::kFull),
               std::invalid_argument);
  EXPECT_THROW(EnergySection(*s.system, s.saddle, 3, d, h, EnergyMode::kFull),
               std::invalid_argument);
}

// On an exactly quadratic Hamiltonian the full closure is the linear one.
TEST(EnergySection, FullIsQuadraticOnAQuadraticModelInThreeDof) {
  const double h = 0.01, d = -0.2;
  const SectionCase s = section_case("rotating_saddle", "saddle", {{"a", "0"}}, d, h);
  const EnergySection full(*s.system, s.saddle, 0, d, h, EnergyMode::kFull);
  const EnergySection quadratic(*s.system, s.saddle, 0, d, h, EnergyMode::kQuadratic);
  for (const VectorXd& x : s.trace.ellipsoid.sample(16)) {
    const VectorXd inner = s.trace.ellipsoid.center + 0.7 * (x - s.trace.ellipsoid.center);
    const std::optional<VectorXd> a = full.state(inner), b = quadratic.state(inner);
    ASSERT_TRUE(a && b);
    EXPECT_LT((*a - *b).norm(), 1e-13);
  }
}

// A 2-DOF model in both forms: the plane's (u, v) and the fixed coordinate's free vector give
// the same states (the plane form keeps the fixed-size arithmetic, the other the dynamic one).
TEST(EnergySection, BothFormsAgreeOnA2DofModel) {
  const ModelEntry& entry = find_model("pcr3bp");
  const ParameterValues values = entry.resolve({{"drag", "internal"}, {"c_h", "0.01"}});
  const auto systemn = entry.make_system(values);
  const VectorXd guess = find_equilibrium(entry, values, "L1").guess;
  const Saddle saddlen = analyze_saddle(*systemn, guess);
  const SectionPlane plane =
      parse_section("dx=-0.01", {"x", "y", "px", "py"}, State(saddlen.state()));
  for (const EnergyMode mode : {EnergyMode::kFull, EnergyMode::kQuadratic}) {
    const EnergySection two(*systemn, saddlen, plane, 1e-4, mode);
    const EnergySection any(*systemn, saddlen, 0, -0.01, 1e-4, mode);
    EXPECT_THROW(any.plane(), std::logic_error);
    EXPECT_THROW(any.state(0.0, 0.0), std::logic_error);
    int closed = 0;
    for (const double u : {-0.004, 0.0, 0.003}) {
      for (const double v : {-0.01, 0.0, 0.008}) {
        const std::optional<State> z2 = two.state(u, v);
        const std::optional<VectorXd> zn = any.state(Eigen::Vector2d(u, v));
        ASSERT_EQ(z2.has_value(), zn.has_value()) << u << " " << v;
        if (!z2) continue;
        ++closed;
        EXPECT_LT((VectorXd(*z2) - *zn).norm(), 1e-15);
        EXPECT_NEAR(two.energy_of(*z2), 1e-4, 1e-16);
        EXPECT_NEAR(any.energy_of(*zn), 1e-4, 1e-16);
      }
    }
    EXPECT_GT(closed, 0);
  }
}

// A section plane belongs to a 2-DOF model: the plane form refuses a 3-DOF saddle by name.
TEST(EnergySection, ThePlaneFormNeedsTwoDegreesOfFreedom) {
  const ModelEntry& entry = find_model("cr3bp");
  const ParameterValues values = entry.resolve({{"preset", "sun-jupiter"}});
  const auto system = entry.make_system(values);
  const Saddle saddle = analyze_saddle(*system, find_equilibrium(entry, values, "L1").guess);
  const SectionPlane plane = make_section(0, -0.01, {"x", "y", "px", "py"});
  try {
    const EnergySection section(*system, saddle, plane, 1e-4, EnergyMode::kFull);
    FAIL() << "a plane section was built on a 3-DOF saddle";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("3 degrees of freedom"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace escape
