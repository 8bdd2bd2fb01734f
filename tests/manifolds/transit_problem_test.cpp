#include "escape/manifolds/transit_problem.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "escape/core/format.hpp"
#include "escape/core/model_registry.hpp"
#include "escape/core/model_system.hpp"
#include "escape/core/models/ball_on_surface.hpp"
#include "escape/manifolds/boundary_method.hpp"
#include "escape/manifolds/transit_boundary.hpp"
#include "planar_transit.hpp"  // the planar form, internal to the kernels
#include "test_support.hpp"

namespace escape {
namespace {

// One problem type, two ways to make it. The planar (section-plane) form of a 2-DOF problem
// gives the same N-DOF view as the problem made from the coordinate and displacement: the
// same equilibrium, the same trace ellipsoid as its own 2-DOF ellipse, the same neck.
TEST(TransitProblem, PlanarAndGeneralFormsOfA2DofProblemAgree) {
  struct Case {
    const char* model;
    const char* equilibrium;
    const char* section;
    double displacement;
    double energy;
  };
  for (const Case& c : {Case{"ball", "saddle", "dx=-0.02", -0.02, 0.01},
                        Case{"pcr3bp", "L1", "dx=-0.002", -0.002, 1e-4}}) {
    SCOPED_TRACE(c.model);
    const ModelEntry& entry = find_model(c.model);
    const ParameterValues values = entry.resolve({});
    const TransitProblem planar =
        make_transit_problem(entry, values, c.equilibrium, c.section, c.energy);
    const TransitProblem general =
        make_transit_problem(entry, values, c.equilibrium, 0, c.displacement, c.energy);
    ASSERT_TRUE(planar.has_planar_form());
    EXPECT_FALSE(general.has_planar_form());
    EXPECT_EQ(planar.degrees_of_freedom(), 2);
    EXPECT_EQ(general.degrees_of_freedom(), 2);
    EXPECT_EQ(planar.fixed(), 0);
    EXPECT_EQ(planar.displacement(), c.displacement);
    ASSERT_TRUE(planar.reaches_section());
    ASSERT_TRUE(general.reaches_section());

    // The planar problem's N-DOF saddle is its fixed-size one, bit for bit where copied.
    const TwoDofSaddle& fixed = detail::planar_form(planar)->saddle();
    EXPECT_EQ(planar.saddle().state(), Eigen::VectorXd(fixed.state()));
    EXPECT_EQ(planar.saddle().linearization.A, Eigen::MatrixXd(fixed.linearization.A));
    EXPECT_NEAR((planar.saddle().state() - general.saddle().state()).norm(), 0.0, 1e-14);
    EXPECT_EQ(planar.saddle().normal_form.lambda, fixed.normal_form.lambda);
    EXPECT_EQ(planar.saddle().normal_form.C, Eigen::MatrixXd(fixed.normal_form.C));

    // The trace: one ellipse, seen by both forms.
    const HyperEllipsoid& e = planar.linear_trace().ellipsoid;
    const Ellipse2& reference = reference_ellipse(planar);
    ASSERT_EQ(e.dimension(), 2);
    EXPECT_NEAR((e.center - reference.center).norm(), 0.0, 1e-12 * reference.semi_axes()[0]);
    EXPECT_NEAR(e.semi_axes[0], reference.semi_axes()[0], 1e-9 * reference.semi_axes()[0]);
    EXPECT_NEAR(e.semi_axes[1], reference.semi_axes()[1], 1e-9 * reference.semi_axes()[0]);
    EXPECT_NEAR(e.volume(), general.linear_trace().ellipsoid.volume(), 1e-9 * e.volume());
    // The neck's width is factor x the largest |xi| over each form's samples of the trace (360
    // equally spaced in angle, 256 quasi-random on the circle): equal to their resolution.
    EXPECT_NEAR(planar.neck().half_width, general.neck().half_width,
                1e-4 * planar.neck().half_width);
  }
}

// The N-DOF view of a planar problem is computed once, whichever thread asks first.
TEST(TransitProblem, ThePlanarProblemsGeneralFormIsComputedOnceAcrossThreads) {
  const ModelEntry& entry = find_model("ball");
  const TransitProblem problem =
      make_transit_problem(entry, entry.resolve({}), "saddle", "dx=-0.02", 0.01);
  std::vector<const SectionTrace*> seen(4, nullptr);
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < seen.size(); ++i) {
    threads.emplace_back([&, i] { seen[i] = &problem.linear_trace(); });
  }
  for (std::thread& t : threads) t.join();
  for (const SectionTrace* t : seen) EXPECT_EQ(t, seen.front());
  // A copy shares it.
  const TransitProblem copy = problem;
  EXPECT_EQ(&copy.linear_trace(), seen.front());
}

// What needs the planar form says so, naming itself and the problem it got.
TEST(TransitProblem, ThePlanarFormIsRequiredByName) {
  const ModelEntry& entry = find_model("cr3bp");
  const TransitProblem problem =
      make_transit_problem(entry, entry.resolve({}), "L1", 0, -0.01, 1e-4);
  EXPECT_EQ(problem.degrees_of_freedom(), 3);
  EXPECT_FALSE(problem.has_planar_form());
  const std::string what =
      testing::message_of([&] { detail::require_planar_form(problem, "the 2-DOF thing"); });
  EXPECT_NE(what.find("the 2-DOF thing needs a 2-DOF problem made from a section plane"),
            std::string::npos)
      << what;
  EXPECT_NE(what.find("3 degrees of freedom"), std::string::npos) << what;
  EXPECT_THROW(TransitProblem(nullptr, problem.saddle(), 0, -0.01, 1e-4), std::invalid_argument);
  EXPECT_THROW(TransitProblem(problem.shared_system(), problem.saddle(), 0, -0.01, -1.0),
               std::invalid_argument);
}

// One factory from a section spec for every N: a 2-DOF model's problem has its planar form,
// a 3-DOF model's the general form, the same problem as the one made from the coordinate and
// displacement (the spec absolute or relative); a section that does not cut the transit is
// refused by name. The kind of the linear reference follows the damping at the saddle.
TEST(TransitProblem, OneFactoryFromASectionSpecForEveryN) {
  const ModelEntry& ball = find_model("ball");
  const TransitProblem planar =
      make_transit_problem(ball, ball.resolve({}), "saddle", "dx=-0.02", 0.01);
  ASSERT_TRUE(planar.has_planar_form());
  EXPECT_EQ(planar.kind(), BoundaryKind::kTube);
  EXPECT_EQ(planar.saddle_state(), planar.saddle().state());
  const TransitProblem damped_ball =
      make_transit_problem(ball, ball.resolve({{"c_d", "0.1"}}), "saddle", "dx=-0.02", 0.01);
  EXPECT_EQ(damped_ball.kind(), BoundaryKind::kEllipsoid);
  // The ball's transit runs along x: a section in y cuts none of it, in 2 DOF as in 3.
  const std::string across = testing::message_of([&] {
    make_transit_problem(ball, ball.resolve({{"c_d", "0.1"}}), "saddle", "dy=0.02", 0.01);
  });
  EXPECT_NE(across.find("section 'dy=0.02': a section in y does not cut the transit boundary"),
            std::string::npos)
      << across;

  const ModelEntry& cr3bp = find_model("cr3bp");
  for (const char* drag : {"none", "internal"}) {
    SCOPED_TRACE(drag);
    const ParameterValues values = std::string(drag) == "none"
                                       ? cr3bp.resolve({})
                                       : cr3bp.resolve({{"drag", drag}, {"c_h", "1e-3"}});
    const TransitProblem spec = make_transit_problem(cr3bp, values, "L1", "dx=-0.01", 1e-4);
    const TransitProblem given = make_transit_problem(cr3bp, values, "L1", 0, -0.01, 1e-4);
    EXPECT_FALSE(spec.has_planar_form());
    EXPECT_EQ(spec.degrees_of_freedom(), 3);
    EXPECT_EQ(spec.fixed(), 0);
    EXPECT_EQ(spec.displacement(), -0.01);
    EXPECT_EQ(spec.saddle_state(), given.saddle().state());
    EXPECT_EQ(spec.linear_trace().ellipsoid.center, given.linear_trace().ellipsoid.center);
    EXPECT_EQ(spec.linear_trace().ellipsoid.semi_axes, given.linear_trace().ellipsoid.semi_axes);
    EXPECT_EQ(spec.kind(),
              std::string(drag) == "none" ? BoundaryKind::kTube : BoundaryKind::kEllipsoid);
    // The absolute form of the same section.
    const std::string absolute = "x=" + format_number(given.saddle().state()[0] - 0.01);
    const TransitProblem at = make_transit_problem(cr3bp, values, "L1", absolute, 1e-4);
    EXPECT_NEAR(at.displacement(), -0.01, 1e-15);
    // At L1 the transit involves the planar motion only: a section in z cuts none of it.
    const std::string what =
        testing::message_of([&] { make_transit_problem(cr3bp, values, "L1", "dz=0.001", 1e-4); });
    EXPECT_NE(what.find("section 'dz=0.001': a section in z does not cut the transit boundary"),
              std::string::npos)
        << what;
  }
}

// A boundary with too few found points is a failure naming its first failed point: by the
// angle of its ray on a section with 2 free coordinates, by its index otherwise.
TEST(TransitProblem, TooFewFoundPointsNameTheFirstFailure) {
  for (const int free : {2, 4}) {
    SCOPED_TRACE(free);
    TransitBoundary b;
    b.method = BoundaryMethod::kBisection;
    b.stop = BoundaryStop::kPartial;
    b.reference.center = Eigen::VectorXd::Zero(free);
    b.reference.semi_axes = Eigen::VectorXd::Ones(free);
    b.reference.axes = Eigen::MatrixXd::Identity(free, free);
    for (int k = 0; k < 4; ++k) {
      BoundaryPoint p;
      p.ok = k != 1 && k != 2;
      p.angle = 0.5 * k;
      if (!p.ok) p.failure = "reason " + std::to_string(k);
      b.points.push_back(p);
    }
    EXPECT_NO_THROW(require_found_points(b, 2));
    std::string what;
    try {
      require_found_points(b, 3);
    } catch (const std::runtime_error& e) {
      what = e.what();
    }
    EXPECT_NE(what.find("bisection found only 2 of 4 boundary points"), std::string::npos) << what;
    EXPECT_NE(what.find(free == 2 ? "first failure (ray at angle 0.5): reason 1"
                                  : "first failure (direction 1): reason 1"),
              std::string::npos)
        << what;
  }
}

// A section plane needs the fixed-size 2-DOF system (what make_system builds for a 2-DOF model);
// a dynamic system of the same model gets the section as a coordinate and a displacement.
TEST(TransitProblem, ASectionPlaneNeedsTheFixedSizeSystem) {
  const auto dynamic = std::make_shared<const ModelSystem<BallOnSurface>>(BallOnSurface());
  const Saddle saddle = analyze_saddle(*dynamic, Eigen::VectorXd::Zero(4));
  const SectionPlane plane = make_section(0, -0.02, {"x", "y", "px", "py"});
  const std::string message =
      testing::message_of([&] { TransitProblem(dynamic, saddle, plane, 0.01); });
  EXPECT_NE(message.find("fixed-size evaluations"), std::string::npos) << message;
  EXPECT_NE(message.find("coordinate and a displacement"), std::string::npos) << message;
  const TransitProblem general(dynamic, saddle, 0, -0.02, 0.01);
  EXPECT_TRUE(general.reaches_section());
  const std::shared_ptr<const DynamicalSystem> fixed = make_system(BallOnSurface());
  const TransitProblem planar(fixed, saddle, plane, 0.01);
  ASSERT_TRUE(planar.has_planar_form());
  EXPECT_EQ(planar.saddle().normal_form.C, saddle.normal_form.C);
}

}  // namespace
}  // namespace escape
