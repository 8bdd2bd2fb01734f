#include "escape/manifolds/neck_classifier.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>

#include "escape/core/model_registry.hpp"
#include "escape/core/model_system.hpp"
#include "escape/core/saddle.hpp"
#include "manifold_test_support.hpp"

namespace escape {
namespace {

TEST(NeckClassifier, TraceCentreTransitsAndFarPointsReturn) {
  const testing::SaddleCase c(testing::ball(1.0, 0.3), 0.01, -0.02, false);
  const NeckClassifier neck(*c.system, c.general, testing::neck_options(0.2));
  const EnergySection section(*c.system, c.general, c.plane, 0.01, EnergyMode::kFull);
  const TwoDofSectionTrace trace = c.linear_trace();
  const auto centre = section.state(trace.ellipse.center[0], trace.ellipse.center[1]);
  ASSERT_TRUE(centre.has_value());
  const NeckResult transit = neck.classify(*centre);
  EXPECT_EQ(transit.outcome, NeckOutcome::kTransitRight) << transit.message;
  EXPECT_EQ(transit.start_side, -1);
  EXPECT_EQ(transit.exit_side, 1);
  EXPECT_GT(transit.exit_time, 0.0);
  const Eigen::Vector2d far =
      trace.ellipse.center + 1.3 * (trace.ellipse.point(1.0) - trace.ellipse.center);
  const auto outside = section.state(far[0], far[1]);
  ASSERT_TRUE(outside.has_value());
  EXPECT_EQ(neck.classify(*outside).outcome, NeckOutcome::kNonTransit);
}

TEST(NeckClassifier, TimeLimitGivesUndecidedNotAGuess) {
  const testing::SaddleCase c(testing::ball(0.0, 0.0), 0.01, -0.02, false);
  NeckOptions options = testing::neck_options(0.2);
  options.time_limit = 1e-3;
  const NeckClassifier neck(*c.system, c.general, options);
  const EnergySection section(*c.system, c.general, c.plane, 0.01, EnergyMode::kFull);
  const NeckResult r = neck.classify(*section.state(0.0, 0.0));
  EXPECT_EQ(r.outcome, NeckOutcome::kUndecided);
  EXPECT_NE(r.message.find("time limit"), std::string::npos) << r.message;
}

// The transit indicator carries the outcome in its sign and the exit time in its size;
// a longer time limit decides an orbit that a short one left undecided.
TEST(NeckClassifier, TransitIndicatorAndLongerTimeLimit) {
  const testing::SaddleCase c(testing::ball(1.0, 0.3), 0.01, -0.02, false);
  NeckOptions options = testing::neck_options(0.2);
  const NeckClassifier neck(*c.system, c.general, options);
  EXPECT_DOUBLE_EQ(neck.lambda(), c.saddle.normal_form.lambda);
  const EnergySection section(*c.system, c.general, c.plane, 0.01, EnergyMode::kFull);
  const TwoDofSectionTrace trace = c.linear_trace();
  const Eigen::Vector2d centre = trace.ellipse.center;
  const Eigen::Vector2d far = centre + 1.3 * (trace.ellipse.point(1.0) - centre);
  const NeckResult transit = neck.classify(*section.state(centre[0], centre[1]));
  const NeckResult back = neck.classify(*section.state(far[0], far[1]));
  ASSERT_EQ(back.outcome, NeckOutcome::kNonTransit);
  EXPECT_DOUBLE_EQ(neck.transit_indicator(transit), std::exp(-neck.lambda() * transit.exit_time));
  EXPECT_DOUBLE_EQ(neck.transit_indicator(back), -std::exp(-neck.lambda() * back.exit_time));

  const State z = *section.state(centre[0], centre[1]);
  const NeckResult hasty = neck.classify(z, 0.5 * transit.exit_time);
  EXPECT_EQ(hasty.outcome, NeckOutcome::kUndecided);
  EXPECT_EQ(neck.transit_indicator(hasty), 0.0);
  const NeckResult patient = neck.classify(z, 2.0 * transit.exit_time);
  EXPECT_EQ(patient.outcome, transit.outcome);
  // (the first step size depends on the time limit, hence not bit for bit)
  EXPECT_NEAR(patient.exit_time, transit.exit_time, 1e-9);
  EXPECT_THROW(neck.classify(z, 0.0), std::invalid_argument);
}

TEST(NeckClassifier, RejectsBadInput) {
  const testing::SaddleCase c(testing::ball(0.0, 0.0), 0.01, -0.02, false);
  EXPECT_THROW(NeckClassifier(*c.system, c.general, testing::neck_options(0.0)),
               std::invalid_argument);
  const NeckClassifier neck(*c.system, c.general, testing::neck_options(0.01));
  EXPECT_THROW(neck.classify(State(-0.02, 0.0, 0.1, 0.0)), std::invalid_argument);  // outside
}

// The neck sized to contain a section's trace: factor x the largest |xi| on it, so every
// trace state starts inside the bounding sections; bad input is rejected.
TEST(NeckContaining, ContainsTheTraceByTheFactor) {
  const testing::SaddleCase c(testing::ball(1.0, 0.3), 0.01, -0.02, false);
  const TwoDofSectionTrace trace = c.linear_trace();
  ASSERT_FALSE(trace.empty) << trace.reason;
  const NeckOptions options = neck_containing(c.general, trace.states, 3.0);
  const NeckClassifier neck(*c.system, c.general, options);
  double reach = 0.0;
  for (const State& dz : trace.states) {
    reach = std::max(reach, std::abs(neck.neck_coordinate(c.saddle.state() + dz)));
  }
  EXPECT_GT(reach, 0.0);
  EXPECT_NEAR(options.half_width, 3.0 * reach, 1e-15 * options.half_width);
  EXPECT_THROW(neck_containing(c.general, std::vector<State>{}, 3.0), std::invalid_argument);
  EXPECT_THROW(neck_containing(c.general, trace.states, 1.0), std::invalid_argument);
  EXPECT_THROW(neck_containing(c.general, std::vector<State>{State::Zero()}, 3.0),
               std::invalid_argument);
  // Displacements of another size than the saddle's state are refused by name.
  try {
    neck_containing(c.general, std::vector<Eigen::VectorXd>{Eigen::VectorXd::Ones(6)}, 3.0);
    FAIL() << "a 6-entry displacement was accepted for a 2-DOF saddle";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("6 entries"), std::string::npos) << e.what();
  }
}

using Eigen::VectorXd;

// In the plane z = p_z = 0 the spatial CR3BP is the planar one: the classifier decides the
// spatial problem's planar states as the planar problem's, with the same neck coordinate and
// the same exit times to the integration tolerance.
TEST(NeckClassifier, InThePlaneTheSpatialProblemDecidesAsThePlanarOne) {
  const std::map<std::string, std::string> drag{{"drag", "internal"}, {"c_h", "0.001"}};
  const ModelEntry& planar = find_model("pcr3bp");
  const ModelEntry& spatial = find_model("cr3bp");
  const ParameterValues pv = planar.resolve(drag), sv = spatial.resolve(drag);
  const auto system2 = planar.make_system(pv);
  const auto system3 = spatial.make_system(sv);
  const Saddle saddle2 = analyze_saddle(*system2, find_equilibrium(planar, pv, "L1").guess);
  const Saddle saddle3 = analyze_saddle(*system3, find_equilibrium(spatial, sv, "L1").guess);
  NeckOptions options;
  options.half_width = 0.03;
  const NeckClassifier c2(*system2, saddle2, options);
  const NeckClassifier c3(*system3, saddle3, options);
  EXPECT_NEAR(c3.lambda(), saddle2.normal_form.lambda, 1e-10);
  EXPECT_NEAR(c3.time_limit(), c2.time_limit(), 1e-8);
  int transits = 0, non_transits = 0;
  for (const double dpx : {-0.01, 0.0, 0.01, 0.03, 0.05}) {
    for (const double dpy : {-0.003, 0.0, 0.003}) {
      const State z2 = saddle2.state() + State(-0.01, 0.0, dpx, dpy);
      VectorXd z3(6);
      z3 << z2[0], z2[1], 0.0, z2[2], z2[3], 0.0;
      EXPECT_NEAR(c3.neck_coordinate(z3), c2.neck_coordinate(z2), 1e-10);
      const NeckResult r2 = c2.classify(z2);
      const NeckResult r3 = c3.classify(z3);
      ASSERT_NE(r2.outcome, NeckOutcome::kUndecided) << r2.message;
      EXPECT_EQ(r3.outcome, r2.outcome) << dpx << " " << dpy;
      EXPECT_EQ(r3.start_side, -1);
      EXPECT_EQ(r3.exit_side, r2.exit_side);
      EXPECT_NEAR(r3.exit_time, r2.exit_time, 1e-7);
      EXPECT_NEAR(c3.transit_indicator(r3), c2.transit_indicator(r2), 1e-8);
      (r3.outcome == NeckOutcome::kNonTransit ? non_transits : transits) += 1;
    }
  }
  EXPECT_GT(transits, 0);
  EXPECT_GT(non_transits, 0);
}

TEST(NeckClassifier, ReportsUndecidedOrbitsAndRejectsBadInputInThreeDof) {
  const ModelEntry& entry = find_model("rotating_saddle");
  const ParameterValues values = entry.resolve({{"a", "0"}});
  const auto system = entry.make_system(values);
  const Saddle saddle = analyze_saddle(*system, find_equilibrium(entry, values, "saddle").guess);
  NeckOptions options;
  options.half_width = 0.5;
  const NeckClassifier c(*system, saddle, options);
  const VectorXd z = VectorXd::Constant(6, 0.01);
  const NeckResult shortly = c.classify(z, 1e-3);  // cannot leave the neck in that time
  EXPECT_EQ(shortly.outcome, NeckOutcome::kUndecided);
  EXPECT_EQ(shortly.flow_stop, FlowStop::kReachedEnd);
  EXPECT_EQ(c.transit_indicator(shortly), 0.0);
  EXPECT_NE(c.classify(z).outcome, NeckOutcome::kUndecided);
  EXPECT_THROW(c.classify(VectorXd::Constant(6, 1.0)), std::invalid_argument);  // outside
  EXPECT_THROW(c.classify(VectorXd::Zero(4)), std::invalid_argument);
  EXPECT_THROW(c.classify(z, 0.0), std::invalid_argument);
  // Every flow method: CVODES Adams at tight tolerances decides as DOP853 does.
  NeckOptions adams = options;
  adams.flow.method = FlowMethod::kAdams;
  adams.flow.relative_tolerance = adams.flow.absolute_tolerance = 1e-12;
  const NeckResult by_dop853 = c.classify(z),
                   by_adams = NeckClassifier(*system, saddle, adams).classify(z);
  EXPECT_EQ(by_adams.outcome, by_dop853.outcome);
  EXPECT_NEAR(by_adams.exit_time, by_dop853.exit_time, 1e-6 * by_dop853.exit_time);
  options.half_width = 0.0;
  EXPECT_THROW(NeckClassifier(*system, saddle, options), std::invalid_argument);
}

}  // namespace
}  // namespace escape
