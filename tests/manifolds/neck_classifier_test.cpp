#include "escape/manifolds/neck_classifier.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "manifold_test_support.hpp"

namespace escape {
namespace {

TEST(NeckClassifier, TraceCentreTransitsAndFarPointsReturn) {
  const testing::SaddleCase c(testing::ball(1.0, 0.3), 0.01, -0.02, false);
  const NeckClassifier neck(*c.system, c.saddle, testing::neck_options(0.2));
  const EnergySection section(*c.system, c.saddle, c.plane, 0.01, EnergyMode::kFull);
  const SectionTrace trace = c.linear_trace();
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
  const NeckClassifier neck(*c.system, c.saddle, options);
  const EnergySection section(*c.system, c.saddle, c.plane, 0.01, EnergyMode::kFull);
  const NeckResult r = neck.classify(*section.state(0.0, 0.0));
  EXPECT_EQ(r.outcome, NeckOutcome::kUndecided);
  EXPECT_NE(r.message.find("time limit"), std::string::npos) << r.message;
}

// The transit indicator carries the outcome in its sign and the exit time in its size;
// a longer time limit decides an orbit that a short one left undecided.
TEST(NeckClassifier, TransitIndicatorAndLongerTimeLimit) {
  const testing::SaddleCase c(testing::ball(1.0, 0.3), 0.01, -0.02, false);
  NeckOptions options = testing::neck_options(0.2);
  const NeckClassifier neck(*c.system, c.saddle, options);
  EXPECT_DOUBLE_EQ(neck.lambda(), c.saddle.normal_form.lambda);
  const EnergySection section(*c.system, c.saddle, c.plane, 0.01, EnergyMode::kFull);
  const SectionTrace trace = c.linear_trace();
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
  EXPECT_THROW(NeckClassifier(*c.system, c.saddle, testing::neck_options(0.0)),
               std::invalid_argument);
  const NeckClassifier neck(*c.system, c.saddle, testing::neck_options(0.01));
  EXPECT_THROW(neck.classify(State(-0.02, 0.0, 0.1, 0.0)), std::invalid_argument);  // outside
}

// The neck sized to contain a section's trace: factor x the largest |xi| on it, so every
// trace state starts inside the bounding sections; bad input is rejected.
TEST(NeckContaining, ContainsTheTraceByTheFactor) {
  const testing::SaddleCase c(testing::ball(1.0, 0.3), 0.01, -0.02, false);
  const SectionTrace trace = c.linear_trace();
  ASSERT_FALSE(trace.empty) << trace.reason;
  const NeckOptions options = neck_containing(c.saddle, trace.states, 3.0);
  const NeckClassifier neck(*c.system, c.saddle, options);
  double reach = 0.0;
  for (const State& dz : trace.states) {
    reach = std::max(reach, std::abs(neck.neck_coordinate(c.saddle.state() + dz)));
  }
  EXPECT_GT(reach, 0.0);
  EXPECT_NEAR(options.half_width, 3.0 * reach, 1e-15 * options.half_width);
  EXPECT_THROW(neck_containing(c.saddle, {}, 3.0), std::invalid_argument);
  EXPECT_THROW(neck_containing(c.saddle, trace.states, 1.0), std::invalid_argument);
  EXPECT_THROW(neck_containing(c.saddle, {State::Zero()}, 3.0), std::invalid_argument);
}

}  // namespace
}  // namespace escape
