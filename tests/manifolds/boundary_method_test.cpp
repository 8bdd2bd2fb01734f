#include "escape/manifolds/boundary_method.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "escape/core/linear_section_trace.hpp"
#include "escape/core/model_registry.hpp"
#include "escape/manifolds/bisection_boundary.hpp"
#include "escape/manifolds/nonlinear_transition_ellipsoid.hpp"
#include "escape/manifolds/stable_manifold_boundary.hpp"
#include "escape/manifolds/stable_manifold_shooting.hpp"
#include "planar_transit.hpp"  // the planar form, internal to the kernels

namespace escape {
namespace {

TransitProblem damped_ball(const char* c_d = "0.5") {
  const ModelEntry& entry = find_model("ball");
  return make_transit_problem(entry, entry.resolve({{"omega", "1"}, {"c_d", c_d}}), "saddle",
                              "dx=-0.02", 0.01);
}

// The damped saddle rotating about a tilted axis: 3 DOF, no planar form.
TransitProblem damped_spatial_saddle() {
  const ModelEntry& entry = find_model("rotating_saddle");
  return make_transit_problem(entry, entry.resolve({{"a", "1"}, {"c", "0.1"}}), "saddle", 0, -0.2,
                              0.01);
}

void expect_same_points(const TransitBoundary& a, const TransitBoundary& b) {
  ASSERT_EQ(a.points.size(), b.points.size());
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    EXPECT_EQ(a.points[i].ok, b.points[i].ok) << i;
    EXPECT_EQ(a.points[i].point, b.points[i].point) << i;
    EXPECT_EQ(a.points[i].direction, b.points[i].direction) << i;
  }
  EXPECT_EQ(a.frame, b.frame);
  EXPECT_EQ(a.reference.center, b.reference.center);
}

BoundaryMethodOptions few_rays(int rays) {
  BoundaryMethodOptions options;
  options.rays = rays;
  options.threads = 1;
  return options;
}

// On a planar problem the kernels are the paper's 2-DOF methods, with their own defaults for
// what the common options do not set.
TEST(ComputeBoundary, RunsThePlanarKernelsOnAPlanarProblem) {
  const TransitProblem problem = damped_ball();
  ASSERT_TRUE(problem.has_planar_form());
  EXPECT_EQ(direction_frame(problem), DirectionFrame::kSymmetric);

  BisectionOptions bisection;
  bisection.rays = 16;
  bisection.threads = 1;
  const TransitBoundary b = compute_boundary(problem, BoundaryMethod::kBisection, few_rays(16));
  expect_same_points(b, bisection_boundary(problem, bisection));
  ASSERT_NE(b.bisection, nullptr);

  ManifoldBoundaryOptions manifold;
  manifold.points = 16;
  manifold.threads = 1;
  const TransitBoundary m = compute_boundary(problem, BoundaryMethod::kManifold, few_rays(16));
  ASSERT_NE(m.manifold, nullptr);  // the closed-curve continuation, from the parameterization
  EXPECT_EQ(m.manifold_shooting, nullptr);
  expect_same_points(m, stable_manifold_boundary(problem, manifold));

  BoundaryMethodOptions flights = few_rays(16);
  flights.start_surface = StartSurface::kQuadraticGraph;
  manifold.start_surface = StartSurface::kQuadraticGraph;
  expect_same_points(compute_boundary(problem, BoundaryMethod::kManifold, flights),
                     stable_manifold_boundary(problem, manifold));

  // The meridians of the ellipsoid reach dx = -0.02 under stronger damping.
  const TransitProblem strongly_damped = damped_ball("2");
  TwoDofNonlinearEllipsoidOptions ellipsoid;
  ellipsoid.threads = 1;
  expect_same_points(compute_boundary(strongly_damped, BoundaryMethod::kEllipsoid, few_rays(12)),
                     nonlinear_ellipsoid_boundary(strongly_damped, 12, ellipsoid));
  expect_same_points(compute_boundary(problem, BoundaryMethod::kLinear, few_rays(12)),
                     linear_boundary(problem, 12));
}

TEST(ComputeBoundary, RunsTheNDofKernelsOnAThreeDofProblem) {
  const TransitProblem problem = damped_spatial_saddle();
  ASSERT_FALSE(problem.has_planar_form());
  EXPECT_EQ(direction_frame(problem), DirectionFrame::kPrincipal);

  ManifoldShootingOptions shooting;
  shooting.rays = 8;
  shooting.threads = 1;
  const TransitBoundary m = compute_boundary(problem, BoundaryMethod::kManifold, few_rays(8));
  ASSERT_NE(m.manifold_shooting, nullptr);
  EXPECT_EQ(m.manifold, nullptr);
  EXPECT_TRUE(m.closed()) << m.message;
  expect_same_points(m, stable_manifold_boundary(problem, shooting));

  NonlinearEllipsoidOptions ellipsoid;
  ellipsoid.threads = 1;
  expect_same_points(compute_boundary(problem, BoundaryMethod::kEllipsoid, few_rays(6)),
                     nonlinear_ellipsoid_boundary(problem, 6, ellipsoid));

  // The parameterization start surface is the planar problem's; asked for here, it is refused
  // with what the problem has.
  BoundaryMethodOptions parameterization = few_rays(8);
  parameterization.start_surface = StartSurface::kParameterization;
  try {
    compute_boundary(problem, BoundaryMethod::kManifold, parameterization);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("3 degrees of freedom"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("kQuadraticGraph"), std::string::npos) << e.what();
  }
}

TEST(ComputeBoundary, AnEmptyTraceIsTheLinearResultAndNoStartForTheOthers) {
  const TransitProblem problem = damped_ball("8");  // the ellipsoid misses dx = -0.02
  ASSERT_FALSE(problem.reaches_section());
  EXPECT_EQ(compute_boundary(problem, BoundaryMethod::kLinear).stop, BoundaryStop::kEmpty);
  for (const BoundaryMethod method :
       {BoundaryMethod::kBisection, BoundaryMethod::kManifold, BoundaryMethod::kEllipsoid}) {
    try {
      compute_boundary(problem, method, few_rays(8));
      FAIL() << to_string(method) << ": no exception";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("the linear trace is empty"), std::string::npos)
          << e.what();
      EXPECT_NE(std::string(e.what()).find(to_string(method)), std::string::npos) << e.what();
    }
  }
}

TEST(ComputeBoundary, RefusesOptionsNamingTheValue) {
  const TransitProblem problem = damped_ball();
  BoundaryMethodOptions options = few_rays(8);
  options.time_limit = -1.0;
  EXPECT_THROW(
      {
        try {
          compute_boundary(problem, BoundaryMethod::kBisection, options);
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find("time_limit"), std::string::npos) << e.what();
          EXPECT_NE(std::string(e.what()).find("-1"), std::string::npos) << e.what();
          throw;
        }
      },
      std::invalid_argument);
  options.time_limit = 0.0;
  options.neck_half_width = std::nan("");
  EXPECT_THROW(compute_boundary(problem, BoundaryMethod::kBisection, options),
               std::invalid_argument);
  options.neck_half_width = 0.0;
  options.rays = 0;  // each method checks its own counts
  EXPECT_THROW(compute_boundary(problem, BoundaryMethod::kBisection, options),
               std::invalid_argument);
}

// The reference of a planar problem is its trace ellipse, with that trace's samples; of any
// other problem the (2N-3)-ellipsoid and trace_points.
TEST(ReferenceTrace, IsTheTraceTheMethodsReferTo) {
  const TransitProblem planar = damped_ball();
  const ReferenceTrace two = reference_trace(planar, 9);
  const TwoDofSectionTrace trace = detail::planar_form(planar)->linear_trace(9);
  ASSERT_FALSE(two.empty);
  EXPECT_EQ(two.ellipsoid.center, Eigen::VectorXd(trace.ellipse.center));
  EXPECT_EQ(two.ellipsoid.shape, Eigen::MatrixXd(trace.ellipse.shape));
  ASSERT_EQ(two.points.size(), 9u);
  for (std::size_t i = 0; i < two.points.size(); ++i) {
    EXPECT_EQ(two.points[i], Eigen::VectorXd(trace.points[i])) << i;
  }
  EXPECT_EQ(two.toward_saddle_fraction, 1.0);

  const TransitProblem spatial = damped_spatial_saddle();
  const ReferenceTrace n = reference_trace(spatial, 20);
  ASSERT_FALSE(n.empty);
  EXPECT_EQ(n.ellipsoid.dimension(), 4);
  EXPECT_EQ(n.ellipsoid.semi_axes, spatial.linear_trace().ellipsoid.semi_axes);
  const std::vector<Eigen::VectorXd> points = trace_points(spatial.linear_trace(), 20);
  ASSERT_EQ(n.points.size(), points.size());
  for (std::size_t i = 0; i < points.size(); ++i) EXPECT_EQ(n.points[i], points[i]) << i;

  const ReferenceTrace empty = reference_trace(damped_ball("8"));
  EXPECT_TRUE(empty.empty);
  EXPECT_NE(empty.reason.find("dx=-0.02"), std::string::npos) << empty.reason;
  EXPECT_TRUE(empty.points.empty());
  EXPECT_THROW(reference_trace(planar, 2), std::invalid_argument);

  // As an ellipse: the rays' reference, bit for bit; refused for 4 free coordinates and for
  // an empty trace, with its reason.
  const Ellipse2 ellipse = reference_ellipse(planar);
  EXPECT_EQ(ellipse.center, detail::planar_form(planar)->reference().center);
  EXPECT_EQ(ellipse.shape, detail::planar_form(planar)->reference().shape);
  EXPECT_EQ(ellipse_of(two.ellipsoid).shape, ellipse.shape);
  EXPECT_THROW(reference_ellipse(spatial), std::invalid_argument);
  try {
    reference_ellipse(damped_ball("8"));
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("dx=-0.02"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace escape
