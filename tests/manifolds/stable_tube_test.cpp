#include "escape/manifolds/stable_tube.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "escape/core/model_system.hpp"
#include "escape/core/models/pcr3bp.hpp"
#include "escape/manifolds/bisection_boundary.hpp"
#include "escape/manifolds/boundary_comparison.hpp"
#include "manifold_test_support.hpp"

namespace escape {
namespace {

constexpr int kRays = 16;

struct Case {
  const char* name;
  double omega;
  double energy;
};

struct TubeCase {
  testing::SaddleCase ball;
  LyapunovOrbit orbit;
  TwoDofSectionTrace linear;

  explicit TubeCase(const Case& k)
      : ball(testing::ball(k.omega, 0.0), k.energy, -0.02, false),
        orbit(lyapunov_orbit(*ball.system, ball.saddle, k.energy)),
        linear(ball.linear_trace(512)) {}
};

double max_pointwise(const std::vector<TubePoint>& a, const std::vector<Eigen::Vector2d>& b,
                     const Ellipse2& reference) {
  std::vector<Eigen::Vector2d> pa;
  for (const auto& p : a) pa.push_back(p.point);
  const Curve na = normalize(pa, reference), nb = normalize(b, reference);
  double d = 0.0;
  for (std::size_t i = 0; i < na.size(); ++i) d = std::max(d, (na[i] - nb[i]).norm());
  return d;
}

class StableTubeCase : public ::testing::TestWithParam<Case> {};

// The conservative transit boundary two ways: the stable tube of the Lyapunov orbit and
// bisection between transit and non-transit orbits, on the same rays of the same section at
// the same energy.
TEST_P(StableTubeCase, AgreesWithBisection) {
  const Case k = GetParam();
  const TubeCase c(k);
  ASSERT_TRUE(c.orbit.summary.converged()) << c.orbit.summary.BriefReport();
  const StableTube tube(*c.ball.system, c.ball.saddle, c.orbit);
  const StableTubeTrace on_rays = tube.trace_on_rays(c.ball.plane, c.linear.ellipse, kRays);
  ASSERT_EQ(on_rays.summary.points_ok, kRays) << on_rays.summary.BriefReport();
  // The phase solve lands on the ray up to the noise of the backward flights.
  EXPECT_LT(on_rays.summary.max_angle_error, 1e-8);

  BisectionOptions options;
  options.rays = kRays;
  options.tolerance = 1e-10;
  options.neck = testing::neck_options(0.2);
  const TransitBoundary bisection = bisection_boundary(c.ball.problem(), options);
  ASSERT_EQ(bisection.points_ok(), kRays) << bisection.message;

  const double pointwise = max_pointwise(on_rays.points, bisection.curve(), c.linear.ellipse);
  const double hausdorff =
      compare_boundaries(on_rays.curve(), bisection.curve(), c.linear.ellipse).relative_hausdorff;
  EXPECT_LE(hausdorff, 1e-6) << k.name;
  EXPECT_LE(pointwise, 1e-6) << k.name;
  // The nonlinear boundary is not the linear trace (the unit circle in these coordinates):
  // the comparison has something to detect.
  double from_linear = 0.0;
  for (const auto& w : normalize(on_rays.curve(), c.linear.ellipse)) {
    from_linear = std::max(from_linear, std::abs(w.norm() - 1.0));
  }
  EXPECT_GT(from_linear, 1000 * hausdorff) << k.name;
  RecordProperty("relative_hausdorff", std::to_string(hausdorff));
  RecordProperty("pointwise", std::to_string(pointwise));
  RecordProperty("from_linear", std::to_string(from_linear));
  std::cout << k.name << ": tube vs bisection relative Hausdorff " << hausdorff << ", pointwise "
            << pointwise << ", tube vs linear (radial) " << from_linear << "; "
            << on_rays.summary.BriefReport() << "; " << bisection.message << "\n";
}

INSTANTIATE_TEST_SUITE_P(Ball, StableTubeCase,
                         ::testing::Values(Case{"stationary_h0_01", 0.0, 0.01},
                                           Case{"stationary_h0_02", 0.0, 0.02},
                                           Case{"rotating_h0_01", 1.0, 0.01},
                                           Case{"rotating_h0_02", 1.0, 0.02}),
                         [](const ::testing::TestParamInfo<Case>& param_info) {
                           return std::string(param_info.param.name);
                         });

// The Sun-Jupiter L1 (conservative): the stable tube of the Lyapunov orbit of energy h
// against bisection on a section on the Sun's side of L1.
TEST(StableTube, Pcr3bpL1AgreesWithBisection) {
  Pcr3bpParameters parameters;
  parameters.mu = kSunJupiterMu;
  const std::shared_ptr<const TwoDofSystem> system = make_two_dof_system(Pcr3bp(parameters));
  const TwoDofSaddle saddle = analyze_saddle(*system, Pcr3bp::lagrange_point(parameters.mu, 1));
  const double h = 1e-4;
  const SectionPlane plane = make_section(0, -0.005, {"x", "y", "px", "py"});
  const LyapunovOrbit orbit = lyapunov_orbit(*system, saddle, h);
  ASSERT_TRUE(orbit.summary.converged()) << orbit.summary.BriefReport();
  const TwoDofSectionTrace linear =
      LinearTransitionBoundary(saddle.linearization, saddle.normal_form, h).trace(plane, 512);
  ASSERT_FALSE(linear.empty) << linear.reason;
  const StableTube tube(*system, saddle, orbit);
  const StableTubeTrace on_rays = tube.trace_on_rays(plane, linear.ellipse, kRays);
  ASSERT_EQ(on_rays.summary.points_ok, kRays) << on_rays.summary.BriefReport();
  BisectionOptions options;
  options.rays = kRays;
  options.tolerance = 1e-10;
  options.neck = testing::neck_options(0.02);
  const TransitBoundary bisection =
      bisection_boundary(TransitProblem(system, saddle, plane, h), options);
  ASSERT_EQ(bisection.points_ok(), kRays) << bisection.message;
  const double pointwise = max_pointwise(on_rays.points, bisection.curve(), linear.ellipse);
  EXPECT_LE(pointwise, 1e-6);
  std::cout << "pcr3bp L1 h 1e-4: tube vs bisection max pointwise " << pointwise << "; "
            << on_rays.summary.BriefReport() << "; " << bisection.message << "\n";
  RecordProperty("pointwise", std::to_string(pointwise));
}

// The trace does not depend on the displacement eps off the orbit.
TEST(StableTube, IndependentOfTheDisplacement) {
  const TubeCase c(Case{"rotating", 1.0, 0.01});
  ASSERT_TRUE(c.orbit.summary.converged());
  StableTubeOptions options;
  const StableTube tube(*c.ball.system, c.ball.saddle, c.orbit, options);
  options.displacement /= 4;
  const StableTube closer(*c.ball.system, c.ball.saddle, c.orbit, options);
  const StableTubeTrace a = tube.trace_on_rays(c.ball.plane, c.linear.ellipse, kRays);
  const StableTubeTrace b = closer.trace_on_rays(c.ball.plane, c.linear.ellipse, kRays);
  ASSERT_EQ(a.summary.points_ok, kRays);
  ASSERT_EQ(b.summary.points_ok, kRays);
  const double d = max_pointwise(a.points, b.curve(), c.linear.ellipse);
  EXPECT_LE(d, 1e-8);
  // The closer start spends longer near the orbit on the way back.
  EXPECT_GT(b.points[0].flight_time, a.points[0].flight_time);
  std::cout << "eps vs eps/4: max pointwise " << d << "\n";
  RecordProperty("eps_difference", std::to_string(d));
}

// The globalized directions are the monodromy's stable eigenvectors all along the orbit,
// and every start point has the orbit's energy.
TEST(StableTube, GlobalizedDirectionsAreStableEigenvectors) {
  const TubeCase c(Case{"stationary", 0.0, 0.01});
  ASSERT_TRUE(c.orbit.summary.converged());
  const StableTube tube(*c.ball.system, c.ball.saddle, c.orbit);
  EXPECT_NEAR(tube.stable_multiplier() * c.orbit.multipliers[0].real(), 1.0, 1e-8);
  const std::size_t k = tube.phases().size() / 3;
  // At z(-phi) the monodromy is Phi(-phi) M Phi(-phi)^-1: integrate z(-phi) over a period.
  const TwoDofVariationalResult r =
      integrate_variational(*c.ball.system, tube.orbit_states()[k], Matrix4::Identity(), 0.0,
                            c.orbit.period, {}, LyapunovOrbitOptions::default_flow());
  const State v = tube.stable_directions()[k];
  const State mv = r.tangents_final * v;
  EXPECT_LE((mv - tube.stable_multiplier() * v).norm(), 1e-6);
  const TubePoint p = tube.point_at_phase(tube.phases()[k], c.ball.plane);
  ASSERT_TRUE(p.ok) << p.failure;
  EXPECT_NEAR(c.ball.system->hamiltonian(p.start), c.orbit.hamiltonian, 1e-14);
  EXPECT_NEAR(c.ball.system->hamiltonian(p.crossing), c.orbit.hamiltonian, 1e-11);
}

TEST(StableTube, RejectsBadInput) {
  const TubeCase c(Case{"stationary", 0.0, 0.01});
  StableTubeOptions options;
  options.displacement = 0.0;
  EXPECT_THROW(StableTube(*c.ball.system, c.ball.saddle, c.orbit, options), std::invalid_argument);
  options = StableTubeOptions();
  options.orbit_points = 2;
  EXPECT_THROW(StableTube(*c.ball.system, c.ball.saddle, c.orbit, options), std::invalid_argument);
  const StableTube tube(*c.ball.system, c.ball.saddle, c.orbit);
  EXPECT_THROW(tube.trace_on_rays(c.ball.plane, c.linear.ellipse, 2), std::invalid_argument);
  EXPECT_THROW(tube.at(-1.0), std::invalid_argument);
}

}  // namespace
}  // namespace escape
