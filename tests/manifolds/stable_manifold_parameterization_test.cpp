#include "escape/manifolds/stable_manifold_parameterization.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <map>
#include <numbers>
#include <string>

#include "escape/core/flow.hpp"
#include "escape/core/model_registry.hpp"
#include "escape/core/model_system.hpp"
#include "manifold_test_support.hpp"

namespace escape {
namespace {

using testing::Case;
using testing::make_case;

const std::map<std::string, std::string> kRotating = {{"omega", "1"}, {"c_d", "0.5"}};
const std::map<std::string, std::string> kPcr3bp = {
    {"mu", "9.537e-4"}, {"drag", "external"}, {"c_h", "0.05"}};

testing::ModelCase rotating_ball() {
  return make_case(
      {"ball_rotating", "ball", kRotating, "saddle", 0, -0.02, 0.01, EnergyMode::kFull});
}
testing::ModelCase pcr3bp() {
  return make_case({"pcr3bp", "pcr3bp", kPcr3bp, "L1", 0, -0.006, 1e-4, EnergyMode::kQuadratic});
}

ParameterizationOptions order(int n) {
  ParameterizationOptions o;
  o.order = n;
  o.sample_spheres = false;
  return o;
}

// A saddle x focus built so that beta2 = 2 delta: x a saddle (stiffness -1) damped by
// c_x = 1/2 (beta2 = c_x / 2 + sqrt(c_x^2 / 4 + 1)), y a focus (stiffness 2) damped by
// c_y = beta2 (delta = beta2 / 2), coupled by x y^2, whose term s2^2 + s3^2 (|sigma2|^2)
// in the fast equation is resonant.
struct ResonantSaddleFocus {
  struct Parameters {};
  const Parameters& parameters() const { return parameters_; }
  template <class T>
  T hamiltonian(const Vector2T<T>& q, const Vector2T<T>& p) const {
    return 0.5 * (p[0] * p[0] + p[1] * p[1]) - 0.5 * q[0] * q[0] + q[1] * q[1] +
           0.5 * q[0] * q[1] * q[1] + 0.2 * q[0] * q[0] * q[0];
  }
  template <class T>
  Vector2T<T> generalized_force(const Vector2T<T>& /*q*/, const Vector2T<T>& p) const {
    const double c_x = 0.5, c_y = 0.25 + std::sqrt(0.0625 + 1.0);
    return Vector2T<T>(-c_x * p[0], -c_y * p[1]);
  }
  Parameters parameters_;
};

// The largest deviation between the true orbit of K(s) and K(phi_R^t(s)) at the times.
double conjugacy_error(const TwoDofSystem& system, const StableManifoldParameterization& p,
                       const Eigen::Vector3d& s, const std::vector<double>& times) {
  FlowOptions flow;
  flow.method = FlowMethod::kDop853;
  flow.relative_tolerance = 1e-13;
  flow.absolute_tolerance = 1e-15;
  double worst = 0.0;
  for (double t : times) {
    const TwoDofFlowResult r = integrate(system, p.point(s), 0.0, t, {}, flow);
    EXPECT_EQ(r.stop, FlowStop::kReachedEnd) << r.message;
    worst = std::max(worst, (r.z_final - p.point(p.flow(s, t))).norm());
  }
  return worst;
}

// The invariance defect f(K) - DK R over a cylinder of the size of the section's trace
// decays geometrically with the order (the defect of the tape's degree 1 is round-off).
TEST(StableManifoldParameterization, InvarianceDefectDecaysWithTheOrder) {
  for (const testing::ModelCase& c : {rotating_ball(), pcr3bp()}) {
    double previous = 0.0;
    for (int n : {6, 10, 14, 18}) {
      const StableManifoldParameterization p(*c.system, c.general, c.energy, order(n));
      EXPECT_LT(p.summary().linear_defect, 1e-12);
      const double e = p.cylinder_error_bound(*c.system, 0.3, 1.0);
      std::cout << "order " << n << ": defect bound on |s1| <= 0.3, |s_focus| <= 1: " << e << "\n";
      if (n > 6) {
        EXPECT_LT(e, 0.05 * previous) << n;
      }
      previous = e;
    }
    EXPECT_LT(previous, 1e-10);
  }
}

// The sphere-sampled estimate grows with the radius and decides a trusted radius where it
// reaches the trust distance.
TEST(StableManifoldParameterization, TrustedRadiusFromTheSampledError) {
  const testing::ModelCase c = rotating_ball();
  ParameterizationOptions o;
  o.order = 16;
  const StableManifoldParameterization p(*c.system, c.general, c.energy, o);
  const ParameterizationSummary& s = p.summary();
  ASSERT_GE(s.radii.size(), 2u);
  EXPECT_GT(s.trusted_radius, 0.2);
  EXPECT_LT(s.trusted_radius, o.max_radius);
  EXPECT_LE(p.error_bound(*c.system, 0.9 * s.trusted_radius), o.trust_distance);
  EXPECT_GT(p.error_bound(*c.system, 1.5 * s.trusted_radius), o.trust_distance);
}

// K(s) flown by the vector field is K(phi_R^t(s)) (over the times where the forward flow,
// which amplifies the distance to W^s by exp(beta1 t), keeps round-off small), and
// converges to the saddle at the rate of R: |z(t) - z*| shrinks by exp(-delta T) over a
// period T of the focus, for a start in the focus plane.
TEST(StableManifoldParameterization, ForwardOrbitConvergesAtTheRateOfR) {
  const testing::ModelCase c = rotating_ball();
  const StableManifoldParameterization p(*c.system, c.general, c.energy, order(20));
  const double beta1 = c.saddle.normal_form.damped.beta1;
  const Eigen::Vector3d s(0.2, 0.6, 0.5);
  const double error = conjugacy_error(*c.system, p, s, {1.0 / beta1, 4.0 / beta1, 8.0 / beta1});
  EXPECT_LT(error, 1e-8 * (p.point(s) - p.equilibrium()).norm());
  const double delta = -p.linear_dynamics()(1, 1), omega = std::abs(p.linear_dynamics()(1, 2));
  const double period = 2.0 * std::numbers::pi / omega;
  ASSERT_LT(beta1 * (1.0 / beta1 + period), 20.0);
  FlowOptions flow;
  flow.method = FlowMethod::kDop853;
  flow.relative_tolerance = 1e-13;
  flow.absolute_tolerance = 1e-15;
  const Eigen::Vector3d focus(0.0, 0.3, 0.0);
  auto distance = [&](double t) {
    return (integrate(*c.system, p.point(focus), 0.0, t, {}, flow).z_final - p.equilibrium())
        .norm();
  };
  const double t1 = 1.0 / beta1;
  const double rate = std::log(distance(t1) / distance(t1 + period)) / period;
  std::cout << "decay rate over a period " << rate << ", delta " << delta << "\n";
  EXPECT_NEAR(rate, delta, 0.01 * delta);
}

// The PCR3BP's weakly damped focus makes terms near-resonant (divisors ~ 2 delta / beta2):
// they are kept in R, which is then nonlinear, and K(s) still flies as phi_R.
TEST(StableManifoldParameterization, NearResonancesOfTheWeaklyDampedFocusStayInR) {
  const testing::ModelCase c = pcr3bp();
  const StableManifoldParameterization p(*c.system, c.general, c.energy, order(20));
  EXPECT_TRUE(p.resonant());
  EXPECT_FALSE(p.summary().resonances.empty());
  for (const ParameterizationResonance& r : p.summary().resonances) {
    EXPECT_LT(r.divisor, 0.05);
    EXPECT_EQ(r.degree % 2, 1);  // lambda_j - alpha . lambda ~ 2 k delta for odd degrees
  }
  const double beta1 = c.saddle.normal_form.damped.beta1;
  const Eigen::Vector3d s(0.2, 0.5, -0.5);
  EXPECT_LT(conjugacy_error(*c.system, p, s, {1.0 / beta1, 8.0 / beta1}),
            1e-8 * (p.point(s) - p.equilibrium()).norm());
}

// beta2 = 2 delta exactly: the term s2^2 + s3^2 of the fast equation cannot be divided by
// its zero divisor and is kept in R; K then solves the invariance equation, and without
// the resonance handling it does not.
TEST(StableManifoldParameterization, ExactResonanceIsKeptInTheConjugateDynamics) {
  const auto system = make_two_dof_system(ResonantSaddleFocus{});
  const TwoDofSaddle saddle = analyze_saddle(*system, State::Zero());
  const Saddle general = testing::general_of(*system, State::Zero());
  ASSERT_EQ(saddle.normal_form.damped.type, DampedSaddleType::kSaddleFocus);
  const double h = 0.01;
  const StableManifoldParameterization p(*system, general, h, order(12));
  const double beta2 = -p.linear_dynamics()(0, 0), delta = -p.linear_dynamics()(1, 1);
  ASSERT_NEAR(beta2, 2.0 * delta, 1e-12);
  const double beta1 = saddle.normal_form.damped.beta1;
  bool fast_resonance = false;
  for (const ParameterizationResonance& r : p.summary().resonances) {
    if (r.direction == 0 && r.degree == 2 && r.exponents == std::array<int, 3>{0, 1, 1}) {
      fast_resonance = true;
      EXPECT_LT(r.divisor, 1e-12);
    }
  }
  EXPECT_TRUE(fast_resonance);
  EXPECT_TRUE(p.resonant());
  // R's fast equation carries (s2^2 + s3^2): the same coefficient on s2^2 and s3^2, none on s2 s3.
  const Eigen::Vector3d r2 = p.dynamics(Eigen::Vector3d(0.0, 0.1, 0.0));
  const Eigen::Vector3d r3 = p.dynamics(Eigen::Vector3d(0.0, 0.0, 0.1));
  EXPECT_GT(std::abs(r2[0]), 1e-4);
  EXPECT_NEAR(r2[0], r3[0], 1e-12);
  const double bound = p.cylinder_error_bound(*system, 0.5, 0.5);
  EXPECT_LT(bound, 1e-8);
  const Eigen::Vector3d s(0.3, 0.4, -0.2);
  EXPECT_LT(conjugacy_error(*system, p, s, {1.0 / beta1, 8.0 / beta1}),
            1e-8 * (p.point(s) - p.equilibrium()).norm());

  ParameterizationOptions divide = order(12);
  divide.resonance_tolerance = 0.0;  // divide by the zero divisor
  const StableManifoldParameterization q(*system, general, h, divide);
  EXPECT_FALSE(q.resonant());
  EXPECT_FALSE(q.cylinder_error_bound(*system, 0.5, 0.5) < 1e-4);
}

TEST(StableManifoldParameterization, InvalidInputIsRejected) {
  const testing::ModelCase c = rotating_ball();
  ParameterizationOptions o;
  o.order = 0;
  EXPECT_THROW(StableManifoldParameterization(*c.system, c.general, c.energy, o),
               std::invalid_argument);
  EXPECT_THROW(StableManifoldParameterization(*c.system, c.general, -1.0), std::invalid_argument);
  const testing::SaddleCase conservative(testing::ball(1.0, 0.0), 0.01, -0.02, false);
  EXPECT_THROW(StableManifoldParameterization(*conservative.system, conservative.general, 0.01),
               std::invalid_argument);
  // K is built on the fixed-size system of a 2-DOF model, and a 3-DOF one is refused by name.
  const ModelEntry& spatial = find_model("cr3bp");
  const ParameterValues values = spatial.resolve({{"drag", "internal"}, {"c_h", "0.001"}});
  const auto system3 = spatial.make_system(values);
  const Saddle saddle3 = analyze_saddle(*system3, find_equilibrium(spatial, values, "L1").guess);
  try {
    const StableManifoldParameterization k3(*system3, saddle3, 0.01);
    FAIL() << "a 3-DOF system was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("3 degrees of freedom"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace escape
