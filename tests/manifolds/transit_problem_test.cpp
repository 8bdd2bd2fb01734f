#include "escape/manifolds/transit_problem.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "escape/core/model_registry.hpp"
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
    ASSERT_NE(planar.planar(), nullptr);
    EXPECT_EQ(general.planar(), nullptr);
    EXPECT_EQ(planar.degrees_of_freedom(), 2);
    EXPECT_EQ(general.degrees_of_freedom(), 2);
    EXPECT_EQ(planar.fixed(), 0);
    EXPECT_EQ(planar.displacement(), c.displacement);
    ASSERT_TRUE(planar.reaches_section());
    ASSERT_TRUE(general.reaches_section());

    // The planar problem's N-DOF saddle is its fixed-size one, bit for bit where copied.
    const TwoDofSaddle& fixed = planar.planar()->saddle();
    EXPECT_EQ(planar.saddle().state(), Eigen::VectorXd(fixed.state()));
    EXPECT_EQ(planar.saddle().linearization.A, Eigen::MatrixXd(fixed.linearization.A));
    EXPECT_NEAR((planar.saddle().state() - general.saddle().state()).norm(), 0.0, 1e-14);
    EXPECT_NEAR(planar.saddle().normal_form.lambda, fixed.normal_form.lambda,
                1e-12 * fixed.normal_form.lambda);

    // The trace: one ellipse, seen by both forms.
    const HyperEllipsoid& e = planar.linear_trace().ellipsoid;
    const Ellipse2& reference = planar.planar()->reference();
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
  EXPECT_EQ(problem.planar(), nullptr);
  const std::string what = testing::message_of([&] { problem.require_planar("the 2-DOF thing"); });
  EXPECT_NE(what.find("the 2-DOF thing needs a 2-DOF problem made from a section plane"),
            std::string::npos)
      << what;
  EXPECT_NE(what.find("3 degrees of freedom"), std::string::npos) << what;
  EXPECT_THROW(TransitProblem(nullptr, problem.saddle(), 0, -0.01, 1e-4), std::invalid_argument);
  EXPECT_THROW(TransitProblem(problem.shared_system(), problem.saddle(), 0, -0.01, -1.0),
               std::invalid_argument);
}

}  // namespace
}  // namespace escape
