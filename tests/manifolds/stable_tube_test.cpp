#include "escape/manifolds/stable_tube.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "escape/core/model_registry.hpp"
#include "escape/core/model_system.hpp"
#include "escape/core/models/pcr3bp.hpp"
#include "escape/manifolds/bisection_boundary.hpp"
#include "escape/manifolds/boundary_comparison.hpp"
#include "escape/manifolds/centre_mode_family.hpp"
#include "manifold_test_support.hpp"

namespace escape {
namespace {

constexpr int kRays = 16;

struct Case {
  const char* name;
  double omega;
  double energy;
};

SectionChoice choice(const SectionPlane& plane) {
  return {plane.coordinate, plane.displacement};
}

// Points of two free coordinates in the plane.
Curve planar(const std::vector<Eigen::VectorXd>& points) {
  Curve out;
  for (const auto& p : points) out.emplace_back(p);
  return out;
}

struct TubeCase {
  testing::SaddleCase ball;
  SectionChoice section;
  LyapunovOrbit orbit;
  TwoDofSectionTrace linear;

  explicit TubeCase(const Case& k)
      : ball(testing::ball(k.omega, 0.0), k.energy, -0.02, false),
        section(choice(ball.plane)),
        orbit(lyapunov_orbit(*ball.system, ball.general, k.energy)),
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
  const StableTube tube(*c.ball.system, c.ball.general, c.orbit);
  const StableTubeTrace on_rays = tube.trace_on_rays(c.section, c.linear.ellipse, kRays);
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
      compare_boundaries(planar(on_rays.curve()), bisection.curve(), c.linear.ellipse)
          .relative_hausdorff;
  EXPECT_LE(hausdorff, 1e-6) << k.name;
  EXPECT_LE(pointwise, 1e-6) << k.name;
  // The nonlinear boundary is not the linear trace (the unit circle in these coordinates):
  // the comparison has something to detect.
  double from_linear = 0.0;
  for (const auto& w : normalize(planar(on_rays.curve()), c.linear.ellipse)) {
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
  const Saddle general = testing::general_of(*system, Pcr3bp::lagrange_point(parameters.mu, 1));
  const double h = 1e-4;
  const SectionPlane plane = make_section(0, -0.005, {"x", "y", "px", "py"});
  const LyapunovOrbit orbit = lyapunov_orbit(*system, general, h);
  ASSERT_TRUE(orbit.summary.converged()) << orbit.summary.BriefReport();
  const TwoDofSectionTrace linear =
      LinearTransitionBoundary(saddle.linearization, saddle.normal_form, h).trace(plane, 512);
  ASSERT_FALSE(linear.empty) << linear.reason;
  const StableTube tube(*system, general, orbit);
  const StableTubeTrace on_rays = tube.trace_on_rays(choice(plane), linear.ellipse, kRays);
  ASSERT_EQ(on_rays.summary.points_ok, kRays) << on_rays.summary.BriefReport();
  BisectionOptions options;
  options.rays = kRays;
  options.tolerance = 1e-10;
  options.neck = testing::neck_options(0.02);
  const TransitBoundary bisection =
      bisection_boundary(TransitProblem(system, general, plane, h), options);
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
  const StableTube tube(*c.ball.system, c.ball.general, c.orbit, options);
  options.displacement /= 4;
  const StableTube closer(*c.ball.system, c.ball.general, c.orbit, options);
  const StableTubeTrace a = tube.trace_on_rays(c.section, c.linear.ellipse, kRays);
  const StableTubeTrace b = closer.trace_on_rays(c.section, c.linear.ellipse, kRays);
  ASSERT_EQ(a.summary.points_ok, kRays);
  ASSERT_EQ(b.summary.points_ok, kRays);
  const double d = max_pointwise(a.points, planar(b.curve()), c.linear.ellipse);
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
  const StableTube tube(*c.ball.system, c.ball.general, c.orbit);
  EXPECT_NEAR(tube.stable_multiplier() * c.orbit.multipliers[0].real(), 1.0, 1e-8);
  const std::size_t k = tube.phases().size() / 3;
  // At z(-phi) the monodromy is Phi(-phi) M Phi(-phi)^-1: integrate z(-phi) over a period.
  const TwoDofVariationalResult r =
      integrate_variational(*c.ball.system, State(tube.orbit_states()[k]), Matrix4::Identity(), 0.0,
                            c.orbit.period, {}, LyapunovOrbitOptions::default_flow());
  const State v = tube.stable_directions()[k];
  const State mv = r.tangents_final * v;
  EXPECT_LE((mv - tube.stable_multiplier() * v).norm(), 1e-6);
  const TubePoint p = tube.point_at_phase(tube.phases()[k], c.section);
  ASSERT_TRUE(p.ok) << p.failure;
  EXPECT_NEAR(c.ball.system->hamiltonian(p.start), c.orbit.hamiltonian, 1e-14);
  EXPECT_NEAR(c.ball.system->hamiltonian(p.crossing), c.orbit.hamiltonian, 1e-11);
}

TEST(StableTube, RejectsBadInput) {
  const TubeCase c(Case{"stationary", 0.0, 0.01});
  StableTubeOptions options;
  options.displacement = 0.0;
  EXPECT_THROW(StableTube(*c.ball.system, c.ball.general, c.orbit, options), std::invalid_argument);
  options = StableTubeOptions();
  options.orbit_points = 2;
  EXPECT_THROW(StableTube(*c.ball.system, c.ball.general, c.orbit, options), std::invalid_argument);
  const StableTube tube(*c.ball.system, c.ball.general, c.orbit);
  EXPECT_THROW(tube.trace_on_rays(c.section, c.linear.ellipse, 2), std::invalid_argument);
  EXPECT_THROW(tube.at(-1.0), std::invalid_argument);
  EXPECT_THROW(tube.point_at_phase(0.0, SectionChoice{2, -0.02}), std::invalid_argument);
}

// The spatial CR3BP (3 DOF) at Sun-Jupiter L1.
testing::GeneralSaddle spatial_l1() {
  return testing::general_saddle("cr3bp", {{"preset", "sun-jupiter"}}, "L1");
}

// Each crossing is on W^s of the orbit: flown forward over its flight time and one period
// more it comes back to its orbit point no farther than it started (eps), where a point off
// W^s by delta is pushed away to ~lambda_u delta (lambda_u ~ 2e3 here). What is left of eps
// is the start's O(eps^2) error and the round trip's integration error, both grown by
// lambda_u over the period. Returns the largest distance over eps.
double worst_return(const DynamicalSystem& system, const StableTube& tube,
                    const StableTubeTrace& trace, double displacement, int stride) {
  double worst = 0.0;
  const double period = tube.orbit().period;
  for (std::size_t k = 0; k < trace.points.size(); k += static_cast<std::size_t>(stride)) {
    const TubePoint& p = trace.points[k];
    EXPECT_TRUE(p.ok) << p.failure;
    if (!p.ok) continue;
    const FlowResult r = integrate(system, p.crossing, 0.0, p.flight_time + period, {},
                                   LyapunovOrbitOptions::default_flow());
    EXPECT_TRUE(r.ok()) << r.message;
    worst = std::max(worst, (r.z_final - tube.orbit_states()[k]).norm() / displacement);
  }
  return worst;
}

// The tube of the spatial problem's in-plane orbit is the planar problem's tube: its
// crossings of x = x* - 0.005 stay in z = pz = 0, and their (dy, dpy) lie on the planar
// tube's trace (its radius in the linear trace's normalized coordinates, interpolated in the
// angle between 1024 phases).
TEST(StableTube, TheSpatialProblemsInPlaneTubeIsThePlanarTube) {
  const testing::GeneralSaddle spatial = spatial_l1();
  Pcr3bpParameters parameters;
  parameters.mu = kSunJupiterMu;
  const std::shared_ptr<const TwoDofSystem> system = make_two_dof_system(Pcr3bp(parameters));
  const State guess = Pcr3bp::lagrange_point(parameters.mu, 1);
  const TwoDofSaddle saddle = analyze_saddle(*system, guess);
  const double h = 1e-4;
  const SectionPlane plane = make_section(0, -0.005, {"x", "y", "px", "py"});
  const Ellipse2 reference =
      LinearTransitionBoundary(saddle.linearization, saddle.normal_form, h).trace(plane).ellipse;

  LyapunovOrbitOptions in_plane;
  in_plane.mode = centre_mode_in_plane(spatial.saddle, 2);
  const LyapunovOrbit orbit = lyapunov_orbit(*spatial.system, spatial.saddle, h, in_plane);
  ASSERT_TRUE(orbit.summary.converged()) << orbit.summary.BriefReport();
  const StableTube tube(*spatial.system, spatial.saddle, orbit);
  const StableTubeTrace trace = tube.trace(choice(plane));
  ASSERT_EQ(trace.summary.points_ok, trace.summary.points) << trace.summary.BriefReport();
  ASSERT_EQ(trace.points[0].point.size(), 4);  // (dy, dz, dpy, dpz)

  const Saddle planar_saddle = testing::general_of(*system, guess);
  const LyapunovOrbit planar_orbit = lyapunov_orbit(*system, planar_saddle, h);
  ASSERT_TRUE(planar_orbit.summary.converged()) << planar_orbit.summary.BriefReport();
  StableTubeOptions fine;
  fine.orbit_points = 1024;
  const StableTubeTrace planar_trace =
      StableTube(*system, planar_saddle, planar_orbit, fine).trace(choice(plane));
  ASSERT_EQ(planar_trace.summary.points_ok, planar_trace.summary.points);
  // The planar radius as a function of the angle.
  std::vector<std::pair<double, double>> polar;
  for (const auto& w : normalize(planar(planar_trace.curve()), reference)) {
    polar.emplace_back(std::atan2(w[1], w[0]), w.norm());
  }
  std::sort(polar.begin(), polar.end());
  auto radius_at = [&](double angle) {
    const auto upper = std::lower_bound(polar.begin(), polar.end(), std::make_pair(angle, 0.0));
    const auto& b = upper == polar.end() ? polar.front() : *upper;
    const auto& a = upper == polar.begin() ? polar.back() : *(upper - 1);
    const double span = std::remainder(b.first - a.first, 2.0 * std::numbers::pi);
    const double t = std::remainder(angle - a.first, 2.0 * std::numbers::pi) / span;
    return a.second + t * (b.second - a.second);
  };
  double off_plane = 0.0, off_tube = 0.0, from_linear = 0.0;
  Curve in_plane_points;
  for (const auto& p : trace.points) {
    off_plane = std::max({off_plane, std::abs(p.point[1]), std::abs(p.point[3])});
    in_plane_points.emplace_back(p.point[0], p.point[2]);
  }
  for (const auto& w : normalize(in_plane_points, reference)) {
    off_tube = std::max(off_tube, std::abs(w.norm() - radius_at(std::atan2(w[1], w[0]))));
    from_linear = std::max(from_linear, std::abs(w.norm() - 1.0));
  }
  EXPECT_LE(off_plane, 1e-12);
  EXPECT_LE(off_tube, 1e-6);
  EXPECT_GT(from_linear, 100 * off_tube);  // the tube is not the linear trace
  EXPECT_LE(worst_return(*spatial.system, tube, trace, StableTubeOptions().displacement, 8), 1.0);
  std::cout << "spatial in-plane tube: off the plane " << off_plane << ", off the planar tube "
            << off_tube << ", from the linear trace " << from_linear << "; lambda_u "
            << orbit.multipliers[0].real() << "\n";
  EXPECT_THROW(tube.trace_on_rays(choice(plane), reference, 16), std::invalid_argument);
}

// The tube of a vertical Lyapunov orbit (out of the plane): it cuts the section in a closed
// curve off the plane z = pz = 0, and each crossing returns onto the orbit.
TEST(StableTube, AVerticalOrbitsTubeReturnsOntoItsOrbit) {
  const testing::GeneralSaddle spatial = spatial_l1();
  LyapunovOrbitOptions vertical;
  vertical.mode = centre_mode_out_of_plane(spatial.saddle, 2);
  const double h = 1e-4;
  const LyapunovOrbit orbit = lyapunov_orbit(*spatial.system, spatial.saddle, h, vertical);
  ASSERT_TRUE(orbit.summary.converged()) << orbit.summary.BriefReport();
  const StableTube tube(*spatial.system, spatial.saddle, orbit);
  const StableTubeTrace trace = tube.trace(SectionChoice{0, -0.005});
  ASSERT_EQ(trace.summary.points_ok, trace.summary.points) << trace.summary.BriefReport();
  double out_of_plane = 0.0;
  for (const auto& p : trace.points) out_of_plane = std::max(out_of_plane, std::abs(p.point[1]));
  EXPECT_GT(out_of_plane, 1e-3);
  const double worst =
      worst_return(*spatial.system, tube, trace, StableTubeOptions().displacement, 4);
  EXPECT_LE(worst, 1.0);
  std::cout << "vertical tube: max |dz| " << out_of_plane << ", worst return " << worst
            << " eps; lambda_u " << orbit.multipliers[0].real() << "; "
            << trace.summary.BriefReport() << "\n";
}

}  // namespace
}  // namespace escape
